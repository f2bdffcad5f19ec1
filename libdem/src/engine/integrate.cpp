// One time step (step.hpp): half kick, drift and the free rotation of every body, the walls
// moved, the forces at the end of the step, the second half kick.
#include "clumpkit/dem/engine/neighbour_list.hpp"
#include "clumpkit/dem/engine/step.hpp"

#include "engine/forces.hpp"
#include "engine/threads.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace clumpkit::dem {
namespace {

// sin x and cos x for |x| < 2e-2 by Taylor to x^7 / x^8 (the next terms are below 1e-19 of
// the value), in Estrin's form (short dependency chains); std::sin/cos beyond.
inline void sin_cos(double x, double& s, double& c) {
  if (std::abs(x) >= 2e-2) {
    s = std::sin(x), c = std::cos(x);
    return;
  }
  const double x2 = x * x, x4 = x2 * x2;
  s = x * ((1 - x2 * (1.0 / 6)) + x4 * ((1.0 / 120) - x2 * (1.0 / 5040)));
  c = (1 - x2 * 0.5) + x4 * (((1.0 / 24) - x2 * (1.0 / 720)) + x4 * (1.0 / 40320));
}

// Free rotation about body axis k for time h: L_body turns by -theta, Q by +theta
// (theta = h L_k / I_k); Q's factor is (cos theta/2, sin theta/2 e_k), normalised by the caller.
// (k a template argument: fixed components, no stores through a run-time index.)
template <int k>
inline void rotate_about(Eigen::Quaterniond& q, Eigen::Vector3d& Lb, const Eigen::Vector3d& inverse_inertia, double h) {
  constexpr int a = (k + 1) % 3, bb = (k + 2) % 3;
  const double theta = h * Lb[k] * inverse_inertia[k];
  double s, c, sin_t, cos_t;
  sin_cos(0.5 * theta, s, c);
  sin_cos(theta, sin_t, cos_t);
  const double la = Lb[a], lb = Lb[bb];
  Lb[a] = cos_t * la + sin_t * lb;  // R(-theta) about e_k
  Lb[bb] = -sin_t * la + cos_t * lb;
  // q (c, s e_k) = (w c - s q_k, c q + s w e_k + s q x e_k)
  const Eigen::Quaterniond p = q;
  q.w() = p.w() * c - s * p.vec()[k];
  q.vec()[k] = c * p.vec()[k] + s * p.w();
  q.vec()[a] = c * p.vec()[a] + s * p.vec()[bb];
  q.vec()[bb] = c * p.vec()[bb] - s * p.vec()[a];
}

// The free rotation of N bodies over h, each split X(h/2) Y(h/2) Z(h) Y(h/2) X(h/2) about its
// principal axes (each part exact): orientation and space-frame angular momentum updated. The
// parts of one body form a long dependent chain; N bodies side by side let the CPU overlap
// them. |q| is brought back to 1 by a Newton step (q (3 - |q|^2) / 2: |q|^2 - 1 goes to its
// square), as each part keeps it to round-off.
template <int N>
void free_rotation(const std::array<Body*, N>& b, double h) {
  Eigen::Vector3d Lb[N], inverse_inertia[N];
  Eigen::Quaterniond q[N];
  for (int m = 0; m < N; ++m)
    q[m] = b[m]->q, Lb[m] = q[m].conjugate() * b[m]->L, inverse_inertia[m] = b[m]->inertia.cwiseInverse();
  for (int m = 0; m < N; ++m) rotate_about<0>(q[m], Lb[m], inverse_inertia[m], 0.5 * h);
  for (int m = 0; m < N; ++m) rotate_about<1>(q[m], Lb[m], inverse_inertia[m], 0.5 * h);
  for (int m = 0; m < N; ++m) rotate_about<2>(q[m], Lb[m], inverse_inertia[m], h);
  for (int m = 0; m < N; ++m) rotate_about<1>(q[m], Lb[m], inverse_inertia[m], 0.5 * h);
  for (int m = 0; m < N; ++m) rotate_about<0>(q[m], Lb[m], inverse_inertia[m], 0.5 * h);
  for (int m = 0; m < N; ++m) {
    q[m].coeffs() *= 1.5 - 0.5 * q[m].squaredNorm();
    b[m]->q = q[m];
    b[m]->L = q[m] * Lb[m];
  }
}


}  // namespace

void step(World& w) {
  if (w.sort_every > 0 && w.spheres.size() >= w.sort_min_spheres &&
      std::llround(w.time / w.dt) % w.sort_every == 0)
    sort_bodies(w);
  if (!w.forces_ready) compute_forces(w);
  const double h = w.dt;
  const int nt = thread_count(w);
  const std::size_t nb = w.bodies.size();
  parallel_for((nb + 1) / 2, nt, [&](std::size_t p) {  // bodies two at a time (free_rotation)
    std::array<Body*, 2> moving;
    int count = 0;
    for (std::size_t k = 2 * p; k < std::min(2 * p + 2, nb); ++k) {
      Body& b = w.bodies[k];
      if (b.fixed) continue;
      b.v += 0.5 * h * b.force / b.mass;  // half kick
      b.L += 0.5 * h * b.torque;
      b.x += h * b.v;                     // drift
      moving[count++] = &b;
    }
    if (count == 2) free_rotation<2>(moving, h);
    if (count == 1) free_rotation<1>({moving[0]}, h);
  });
  w.time += h;  // forces below belong to the end of the step (walls moved there)
  for (auto& m : w.meshes) move_wall(m, w.time);
  compute_forces_then_kick(w, 0.5 * h);  // and the second half kick
}

}  // namespace clumpkit::dem
