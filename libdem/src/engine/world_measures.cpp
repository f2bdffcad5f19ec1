#include "clumpkit/dem/engine/world_measures.hpp"

#include <cmath>

namespace clumpkit::dem {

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
