#include "clumpkit/dem/insertion.hpp"

#include "clumpkit/error.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <random>

namespace clumpkit::dem {

double BodyTemplate::bounding_radius() const {
  double r = 0;
  for (const auto& [c, rad] : spheres) r = std::max(r, c.norm() + rad);
  return r;
}

BodyTemplate body_template(const shape::Clump& c) {
  BodyTemplate t;
  for (const auto& s : c.spheres) t.spheres.push_back({s.centre, s.radius});
  t.mass = c.mass();
  t.inertia = c.density * c.principal_moments;
  return t;
}

BodyTemplate BodyTemplate::scaled(double s) const {
  BodyTemplate t = *this;
  for (auto& [c, r] : t.spheres) c *= s, r *= s;
  t.mass *= s * s * s;
  t.inertia *= std::pow(s, 5);
  return t;
}

namespace {

// Portable uniform in [0, 1) and standard normal (Box-Muller) from a 64-bit Mersenne Twister.
struct Rng {
  std::mt19937_64 e;
  double uniform() { return static_cast<double>(e() >> 11) * 0x1.0p-53; }
  double normal() {
    const double u1 = 1 - uniform(), u2 = uniform();
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
  }
  // Uniform random rotation (Shoemake 1992).
  Eigen::Quaterniond rotation() {
    const double u1 = uniform(), u2 = 2 * std::numbers::pi * uniform(), u3 = 2 * std::numbers::pi * uniform();
    const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
    return Eigen::Quaterniond(b * std::cos(u3), a * std::sin(u2), a * std::cos(u2), b * std::sin(u3));
  }
};

}  // namespace

InsertionResult insert_bodies(World& w, const BodyTemplate& t, const Insertion& how) {
  if (t.spheres.empty() || !(t.mass > 0)) throw Error("an insertion template needs spheres and a positive mass");
  if ((how.hi - how.lo).minCoeff() <= 0) throw Error("the insertion region is empty (hi must exceed lo)");
  Rng rng{std::mt19937_64(how.seed)};
  InsertionResult res;
  for (int k = 0; k < how.count; ++k) {
    double s = 1;
    if (!how.size_classes.empty()) {
      const auto n = how.size_classes.size();
      s = how.size_classes[std::min(n - 1, static_cast<std::size_t>(rng.uniform() * static_cast<double>(n)))];
    } else if (how.size_sd > 0) {
      s = 1 + how.size_sd * std::clamp(rng.normal(), -3.0, 3.0);
    }
    const BodyTemplate b = t.scaled(s);
    const double R = b.bounding_radius();
    const Eigen::Vector3d lo = how.lo + Eigen::Vector3d::Constant(R), hi = how.hi - Eigen::Vector3d::Constant(R);
    if ((hi - lo).minCoeff() < 0)
      throw Error(fmt::format("the insertion region is smaller than one body (bounding radius {:.3g} m); "
                              "enlarge the region", R));
    bool placed = false;
    for (int attempt = 0; attempt < how.max_attempts_per_body && !placed; ++attempt) {
      const Eigen::Vector3d p(lo.x() + rng.uniform() * (hi.x() - lo.x()), lo.y() + rng.uniform() * (hi.y() - lo.y()),
                              lo.z() + rng.uniform() * (hi.z() - lo.z()));
      const Eigen::Quaterniond q = how.random_orientation ? rng.rotation() : Eigen::Quaterniond::Identity();
      bool free = true;
      for (const auto& [c, r] : b.spheres) {
        const Eigen::Vector3d pc = p + q * c;
        for (const auto& o : w.spheres) {
          const Body& ob = w.bodies[o.body];
          if ((ob.x + ob.q * o.offset - pc).norm() < r + o.radius) {
            free = false;
            break;
          }
        }
        if (!free) break;
      }
      if (!free) continue;
      const int id = add_body(w, b.spheres, b.mass, b.inertia, how.material, p, q);
      w.bodies[id].v = how.velocity;
      res.scales.push_back(s);
      placed = true;
    }
    if (!placed) break;  // the region is full
    ++res.inserted;
  }
  return res;
}

}  // namespace clumpkit::dem
