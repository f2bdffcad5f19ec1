#include "clumpkit/dem/step.hpp"

#include "clumpkit/error.hpp"
#include "neighbours.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace clumpkit::dem {
namespace {

// Contact geometry, computed once and handed to the laws.
struct ContactGeometry {
  double delta = 0;          // overlap
  Eigen::Vector3d n;         // unit normal, from j (or the wall) to i
  Eigen::Vector3d point;     // contact point
  double r_eff = 0, m_eff = 0;
  double r_i = 0, r_j = 0;   // sphere radii (r_j = 0 for a wall)
  Eigen::Vector3d v_rel;     // velocity of i's material point relative to j's, at the contact
};

// What one contact does: the force on i, the torques about the centres of mass of i and j.
struct ContactResponse {
  Eigen::Vector3d f, torque_i, torque_j;
};

// The two bodies of a contact as the laws see them (j absent for a wall).
struct BodySide {
  const Body* body = nullptr;
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();
};

// splitmix64 finaliser: spreads wall-feature keys.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t mesh_feature_key(std::size_t k, const MeshContact& mc) {
  const std::uint64_t h = mix((k << 2) | static_cast<std::uint64_t>(mc.feature)) * 3 ^
                          mix(mc.feature_id + 0x9e3779b97f4a7c15ULL * (k + 1));
  return (h >> 2) | (std::uint64_t(1) << 62);  // planes use their small index
}

PairParameters parameters(const World& w, int ma, int mb) {
  const Interaction& it = w.interaction(ma, mb);
  return {effective_youngs(w.materials[ma].elastic, w.materials[mb].elastic),
          effective_shear(w.materials[ma].elastic, w.materials[mb].elastic), damping_ratio(it.restitution),
          it.friction, it.rolling_friction, it.rolling_damping};
}

// Hertz-Mindlin with the world's rolling model; updates the contact's shear and rolling spring.
ContactResponse respond(const World& w, const ContactGeometry& g, const PairParameters& p, Eigen::Vector3d& shear,
                        Eigen::Vector3d& spring, const BodySide& i, const BodySide& j) {
  const double vn = g.v_rel.dot(g.n);
  const Eigen::Vector3d vt = g.v_rel - vn * g.n;
  const NormalForce fn = hertz_normal(p, g.r_eff, g.m_eff, g.delta, vn);
  const Eigen::Vector3d ft = tangential_history(shear, vt, g.n, w.dt, fn, p.friction);
  ContactResponse r;
  r.f = fn.total * g.n + ft;
  r.torque_i = (g.point - i.body->x).cross(r.f);
  r.torque_j = j.body ? Eigen::Vector3d(-(g.point - j.body->x).cross(r.f)) : Eigen::Vector3d::Zero();
  if (p.rolling_friction <= 0 || w.rolling == RollingModel::none) return r;
  if (w.rolling == RollingModel::standard) {
    r.torque_i += rolling_standard(p.rolling_friction, fn.total, (g.point - i.body->x).norm(), i.omega);
    if (j.body) r.torque_j += rolling_standard(p.rolling_friction, fn.total, (g.point - j.body->x).norm(), j.omega);
    return r;
  }
  Eigen::Vector3d tau;
  if (w.rolling == RollingModel::cdt) {
    tau = rolling_cdt(p.rolling_friction, fn.elastic, g.r_eff, i.omega - j.omega, g.n);
  } else {
    // I_r = 1.4 (m_i R_i^2)(m_j R_j^2)/(m_i R_i^2 + m_j R_j^2); a wall: 1.4 m_i R_i^2.
    const double ai = i.body->mass * g.r_i * g.r_i;
    const double aj = j.body ? j.body->mass * g.r_j * g.r_j : 0;
    const double inertia_r = j.body ? 1.4 * ai * aj / (ai + aj) : 1.4 * ai;
    tau = rolling_epsd(spring, p.rolling_friction, p.rolling_damping, fn.kn, fn.total, g.r_eff, inertia_r,
                       i.omega - j.omega, g.n, w.dt);
  }
  r.torque_i += tau;
  r.torque_j -= tau;
  return r;
}

Eigen::Vector3d point_velocity(const Body& b, const Eigen::Vector3d& omega, const Eigen::Vector3d& c) {
  return b.v + omega.cross(c - b.x);
}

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

// Sphere i (one of cs.wall_spheres) against its near planes and candidate mesh triangles;
// carries the slot history.
void wall_contacts(World& w, const std::vector<PairParameters>& table, std::size_t i, double& max_overlap) {
  ContactState& cs = w.contacts;
  const std::uint64_t planes_near = cs.plane_mask[i];
  const Sphere& si = w.spheres[i];
  const Body& b = w.bodies[si.body];
  const Eigen::Vector3d p = cs.centre(i);
  const BodySide side{&b, cs.body_omega[si.body]};
  WallContact* slots = &cs.wall[i * ContactState::wall_slots];
  const int old_count = cs.wall_count[i];
  WallContact now[ContactState::wall_slots];  // uninitialised scratch
  int count = 0;
  const std::size_t nm = w.materials.size();
  const auto add = [&](std::uint64_t key, int wall, const ContactGeometry& g, int material, const Eigen::Vector3d& drift) {
    if (count == ContactState::wall_slots)
      throw Error(fmt::format("sphere {} touches more than {} wall features at t = {:.6g} s; coarsen the wall mesh "
                              "or check for a crushed particle", i, ContactState::wall_slots, w.time));
    WallContact c;
    c.key = key, c.wall = wall, c.shear.setZero(), c.roll.setZero();
    for (int s = 0; s < old_count; ++s)
      if (slots[s].key == key) c.shear = slots[s].shear, c.roll = slots[s].roll;
    ContactGeometry gg = g;
    gg.v_rel -= drift;
    const ContactResponse r = respond(w, gg, table[si.material * nm + material], c.shear, c.roll, side, BodySide{});
    c.force = r.f, c.torque = r.torque_i;  // summed into the body by compute_forces
    max_overlap = std::max(max_overlap, g.delta / si.radius);
    now[count++] = c;
  };
  for (std::size_t k = 0; k < w.planes.size(); ++k) {
    if (!(planes_near >> std::min<std::size_t>(k, 63) & 1)) continue;
    const Plane& pl = w.planes[k];
    const double h = (p - pl.point).dot(pl.normal), delta = si.radius - h;
    if (delta <= 0) continue;
    ContactGeometry g;
    g.delta = delta;
    g.n = pl.normal;
    g.point = p - g.n * (si.radius - 0.5 * delta);
    g.r_eff = g.r_i = si.radius;
    g.m_eff = b.mass;
    g.v_rel = point_velocity(b, side.omega, g.point);
    add(k, static_cast<int>(k), g, pl.material, Eigen::Vector3d::Zero());
  }
  // Mesh walls: candidates come grouped by mesh, each mesh's triangles one span.
  for (int c = cs.mesh_first[i]; c < cs.mesh_first[i + 1];) {
    const int k = cs.mesh_id[c];
    int e = c;
    while (e < cs.mesh_first[i + 1] && cs.mesh_id[e] == k) ++e;
    const MeshWall& mw = w.meshes[k];
    for (const MeshContact& mc : mesh_contacts(mw, p, si.radius, std::span<const int>(&cs.mesh_triangle[c], e - c))) {
      const double dist = mc.distance;
      if (dist <= 0) continue;
      ContactGeometry g;
      g.delta = si.radius - dist;
      g.n = (p - mc.point) / dist;
      g.point = mc.point - 0.5 * g.delta * g.n;  // midway between the wall and the sphere surface
      g.r_eff = g.r_i = si.radius;
      g.m_eff = b.mass;
      g.v_rel = point_velocity(b, side.omega, g.point);
      add(mesh_feature_key(k, mc), static_cast<int>(w.planes.size()) + k, g, mw.material,
          wall_velocity(mw, mc.point, w.time));
    }
    c = e;
  }
  std::copy(now, now + count, slots);
  cs.wall_count[i] = count;
}

}  // namespace

void compute_forces(World& w) {
  ContactState& cs = w.contacts;
  const std::size_t n = w.spheres.size(), nb = w.bodies.size();
  const int nt = thread_count(w);
  cs.body_rotation.resize(nb);
  cs.body_omega.resize(nb);
  cs.sphere_xr.resize(n);
  // Each body's rotation and spin, then (when the list knows which spheres are whose) its
  // spheres' centres in the same pass.
  const bool grouped = body_spheres_known(w);
  parallel_for(nb, nt, [&](std::size_t b) {
    const Body& body = w.bodies[b];
    const Eigen::Matrix3d R = body.q.toRotationMatrix();
    cs.body_rotation[b] = R;
    cs.body_omega[b] = R * (R.transpose() * body.L).cwiseQuotient(body.inertia);  // w = R I^-1 R^T L
    if (grouped)
      for (int i = cs.body_first[b]; i < cs.body_first[b + 1]; ++i)
        cs.sphere_xr[i] << body.x + R * w.spheres[i].offset, w.spheres[i].radius;
  });
  if (!grouped)
    parallel_for(n, nt, [&](std::size_t i) {
      const Sphere& s = w.spheres[i];
      cs.sphere_xr[i] << w.bodies[s.body].x + cs.body_rotation[s.body] * s.offset, s.radius;
    });
  if (needs_rebuild(w)) build_neighbours(w);

  const std::size_t nm = w.materials.size();
  std::vector<PairParameters>& table = cs.parameters;
  table.resize(nm * nm);
  for (std::size_t a = 0; a < nm; ++a)
    for (std::size_t b = 0; b < nm; ++b) table[a * nm + b] = parameters(w, static_cast<int>(a), static_cast<int>(b));

  // Pairs: each entry evaluated once, histories on the entries. Per sphere the forces are summed
  // in one fixed order: the entries where it is the partner (ascending i), then its own
  // (ascending j), so the result never depends on the thread count. Each thread takes one run
  // of rows [lo, hi) and scatters into its own spheres only. Entries reaching past hi ("cross"
  // entries: the last of their rows) are evaluated first and kept on the entry; after a
  // barrier each thread starts its spheres from the cross entries that reach them (rows below
  // lo, which come first in that order), then walks its rows, scattering the rest and adding
  // its cross entries' kept results at the end of each row. One thread: no cross entries.
  cs.sphere_force.resize(n);
  cs.sphere_torque.resize(n);
  // Evaluates entry e of row i: false when the spheres do not touch (the history then ends).
  const auto evaluate = [&](std::size_t i, int e, ContactResponse& r, double& worst) __attribute__((always_inline)) {
    const int j = cs.other[e];
    const Eigen::Vector4d d4 = cs.sphere_xr[i] - cs.sphere_xr[j];
    const double reach = cs.sphere_xr[i][3] + cs.sphere_xr[j][3];
    const double dist2 = d4.head<3>().squaredNorm();
    if (dist2 >= reach * reach || dist2 == 0) {
      if (cs.touching[e]) cs.shear[e].setZero(), cs.roll[e].setZero(), cs.touching[e] = 0;
      return false;
    }
    const Sphere& si = w.spheres[i];
    const Sphere& sj = w.spheres[j];
    const double dist = std::sqrt(dist2);
    ContactGeometry g;
    g.delta = reach - dist;
    g.n = d4.head<3>() / dist;
    g.point = cs.centre(j) + g.n * (sj.radius - 0.5 * g.delta);
    g.r_eff = harmonic(si.radius, sj.radius);
    g.r_i = si.radius, g.r_j = sj.radius;
    const Body& bi = w.bodies[si.body];
    const Body& bj = w.bodies[sj.body];
    const BodySide side_i{&bi, cs.body_omega[si.body]}, side_j{&bj, cs.body_omega[sj.body]};
    g.m_eff = harmonic(bi.fixed ? INFINITY : bi.mass, bj.fixed ? INFINITY : bj.mass);
    g.v_rel = point_velocity(bi, side_i.omega, g.point) - point_velocity(bj, side_j.omega, g.point);
    r = respond(w, g, table[si.material * nm + sj.material], cs.shear[e], cs.roll[e], side_i, side_j);
    cs.touching[e] = 1;
    worst = std::max(worst, g.delta / std::min(si.radius, sj.radius));
    return true;
  };
  const int pair_threads = (nt <= 1 || n < parallel_min) ? 1 : nt;
  const auto pass = [&](int t, int nts) {  // thread t of nts
    const std::size_t lo = n * t / nts, hi = n * (t + 1) / nts;
    double worst = 0;
    ContactResponse r;
    for (std::size_t i = lo; i < hi; ++i)  // cross entries: the tail of each row
      for (int e = cs.first[i + 1] - 1; e >= cs.first[i] && static_cast<std::size_t>(cs.other[e]) >= hi; --e)
        if (evaluate(i, e, r, worst)) cs.force[e] = r.f, cs.torque_i[e] = r.torque_i, cs.torque_j[e] = r.torque_j;
#pragma omp barrier
    for (std::size_t j = lo; j < hi; ++j) {  // start from the cross entries reaching j (rows below lo)
      Eigen::Vector3d f = Eigen::Vector3d::Zero(), tq = Eigen::Vector3d::Zero();
      for (int k = cs.rev_first[j]; k < cs.rev_first[j + 1] && static_cast<std::size_t>(cs.rev_row[k]) < lo; ++k) {
        const int e = cs.rev_entry[k];
        if (cs.touching[e]) f -= cs.force[e], tq += cs.torque_j[e];
      }
      cs.sphere_force[j] = f, cs.sphere_torque[j] = tq;
    }
    for (std::size_t i = lo; i < hi; ++i)
      for (int e = cs.first[i]; e < cs.first[i + 1]; ++e) {
        const auto j = static_cast<std::size_t>(cs.other[e]);
        if (j >= hi) {
          if (cs.touching[e]) cs.sphere_force[i] += cs.force[e], cs.sphere_torque[i] += cs.torque_i[e];
        } else if (evaluate(i, e, r, worst)) {
          cs.sphere_force[i] += r.f, cs.sphere_torque[i] += r.torque_i;
          cs.sphere_force[j] -= r.f, cs.sphere_torque[j] += r.torque_j;
        }
      }
    return worst;
  };
  double max_overlap = 0;
  if (pair_threads == 1) {
    max_overlap = pass(0, 1);
  } else {
#pragma omp parallel num_threads(pair_threads) reduction(max : max_overlap)
    max_overlap = std::max(max_overlap, pass(omp_get_thread_num(), omp_get_num_threads()));
  }
  std::string failure;  // an exception may not leave an OpenMP region
  const std::vector<int>& near_walls = cs.wall_spheres;
  max_overlap = std::max(max_overlap, parallel_for_max(near_walls.size(), nt, [&](std::size_t k) {
    double worst = 0;
    try {
      wall_contacts(w, table, near_walls[k], worst);
    } catch (const Error& e) {
#pragma omp critical(clumpkit_wall_failure)
      if (failure.empty()) failure = e.what();
    }
    return worst;
  }));
  if (!failure.empty()) throw Error(failure);
  w.max_overlap_ratio = max_overlap;
  // Per body, per sphere: its pair forces, then its wall contacts in slot order; spheres in order.
  parallel_for(nb, nt, [&](std::size_t b) {
    Body& body = w.bodies[b];
    body.force = body.mass * w.gravity;
    body.torque.setZero();
    for (int i = cs.body_first[b]; i < cs.body_first[b + 1]; ++i) {
      Eigen::Vector3d f = cs.sphere_force[i], t = cs.sphere_torque[i];
      const WallContact* slot = &cs.wall[static_cast<std::size_t>(i) * ContactState::wall_slots];
      for (int k = 0; k < cs.wall_count[i]; ++k) f += slot[k].force, t += slot[k].torque;
      body.force += f, body.torque += t;
    }
  });
  // Wall reactions, summed in sphere order.
  w.plane_forces.assign(w.planes.size(), Eigen::Vector3d::Zero());
  w.mesh_forces.assign(w.meshes.size(), Eigen::Vector3d::Zero());
  const std::size_t np = w.planes.size();
  for (int i : near_walls)  // ascending; the other spheres have no wall contact
    for (int s = 0; s < cs.wall_count[i]; ++s) {
      const WallContact& c = cs.wall[static_cast<std::size_t>(i) * ContactState::wall_slots + s];
      (static_cast<std::size_t>(c.wall) < np ? w.plane_forces[c.wall] : w.mesh_forces[c.wall - np]) -= c.force;
    }
  w.forces_ready = true;
}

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
  compute_forces(w);
  parallel_for(w.bodies.size(), nt, [&](std::size_t k) {
    Body& b = w.bodies[k];
    if (b.fixed) return;
    b.v += 0.5 * h * b.force / b.mass;  // second half kick
    b.L += 0.5 * h * b.torque;
  });
}

double rms_speed(const World& w) {
  double m = 0;
  for (const auto& b : w.bodies) m += b.mass;
  return m > 0 ? std::sqrt(2 * kinetic_energy(w) / m) : 0;  // sqrt(2 KE / M)
}

double kinetic_energy(const World& w) {
  double e = 0;
  for (const auto& b : w.bodies) {
    if (b.fixed) continue;
    const Eigen::Vector3d Lb = b.q.conjugate() * b.L;
    e += 0.5 * b.mass * b.v.squaredNorm() + 0.5 * Lb.cwiseProduct(Lb).cwiseQuotient(b.inertia).sum();
  }
  return e;
}

Eigen::Vector3d total_angular_momentum(const World& w) {
  Eigen::Vector3d L = Eigen::Vector3d::Zero();
  for (const auto& b : w.bodies) L += b.L + b.mass * b.x.cross(b.v);
  return L;
}

}  // namespace clumpkit::dem
