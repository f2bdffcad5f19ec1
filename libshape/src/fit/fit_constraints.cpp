#include "fit_constraints.hpp"

#include <algorithm>
#include <cmath>

namespace clumpkit::shape::fit {

double containment_penalty(const std::vector<Eigen::Vector3d>& surface, double tol, double r_eq, const double* x,
                           std::size_t dim, double* grad) {
  const double k = 1.0 / (surface.size() * r_eq * r_eq);
  double p = 0;
  for (std::size_t i = 0; i < dim / 4; ++i) {
    const Eigen::Vector3d c(x[4 * i], x[4 * i + 1], x[4 * i + 2]);
    const double reach = x[4 * i + 3] - tol;
    if (reach <= 0) continue;
    for (const auto& q : surface) {
      const Eigen::Vector3d d = c - q;
      const double d2 = d.squaredNorm();
      if (d2 >= reach * reach) continue;
      const double dist = std::sqrt(d2), g = reach - dist;
      p += k * g * g;
      if (!grad) continue;
      grad[4 * i + 3] += 2 * k * g;
      if (dist > 0)
        for (int a = 0; a < 3; ++a) grad[4 * i + a] -= 2 * k * g * d[a] / dist;
    }
  }
  return p;
}

double overlap_penalty(double r_eq, const double* x, std::size_t dim, double* grad) {
  const double k = 1.0 / (r_eq * r_eq);
  double p = 0;
  for (std::size_t i = 0; i < dim / 4; ++i)
    for (std::size_t j = i + 1; j < dim / 4; ++j) {
      const Eigen::Vector3d d(x[4 * i] - x[4 * j], x[4 * i + 1] - x[4 * j + 1], x[4 * i + 2] - x[4 * j + 2]);
      const double dist = d.norm(), g = x[4 * i + 3] + x[4 * j + 3] - dist;
      if (g <= 0) continue;
      p += k * g * g;
      if (!grad) continue;
      grad[4 * i + 3] += 2 * k * g, grad[4 * j + 3] += 2 * k * g;
      if (dist > 0)
        for (int a = 0; a < 3; ++a) grad[4 * i + a] -= 2 * k * g * d[a] / dist, grad[4 * j + a] += 2 * k * g * d[a] / dist;
    }
  return p;
}

bool move_inward(const MeshOracle& oracle, const std::vector<Candidate>& candidates, double r_min, double tol,
                 Eigen::Vector3d& c) {
  Eigen::Vector3d g;
  double sd = oracle.signed_distance(c, &g);
  if (sd + tol >= r_min) return false;
  const Eigen::Vector3d start = c;
  for (int step = 0; step < 20 && sd + tol < r_min; ++step) {
    c += (r_min - tol - sd + 1e-3 * tol) * g;
    sd = oracle.signed_distance(c, &g);
  }
  if (sd + tol >= r_min) return true;
  double best = 1e300;
  for (const Candidate& k : candidates)
    if (k.radius >= r_min)
      if (const double d = (k.centre - start).squaredNorm(); d < best) best = d, c = k.centre;
  return true;
}

void shrink_apart(std::vector<Sphere>& s) {
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j)
      if (const double d = (s[i].centre - s[j].centre).norm(); s[i].radius + s[j].radius > d) {
        const double k = d / (s[i].radius + s[j].radius) * (1 - 1e-12);  // touching, never a rounding's overlap
        s[i].radius *= k, s[j].radius *= k;
      }
}

void grow_to_touch(std::vector<Sphere>& s, const std::vector<double>& room) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    double r = room[i];
    for (std::size_t j = 0; j < s.size(); ++j)
      if (j != i) r = std::min(r, ((s[i].centre - s[j].centre).norm() - s[j].radius) * (1 - 1e-12));
    s[i].radius = std::max(s[i].radius, r);
  }
}

double largest_overlap(const std::vector<Sphere>& s) {
  double worst = -1e300;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j)
      worst = std::max(worst, s[i].radius + s[j].radius - (s[i].centre - s[j].centre).norm());
  return worst;
}

}  // namespace clumpkit::shape::fit
