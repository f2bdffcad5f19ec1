#include "clumpkit/dem/engine/insertion.hpp"

#include "clumpkit/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <unordered_map>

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

// The spheres already placed, hashed on a uniform grid of cells at least one largest diameter
// wide: a trial sphere's overlaps are looked for in the cells around it, not among every sphere
// (the all-pairs search cost 1e11 distance tests for the laboratory's box of 50,000 seeds).
// Cells that share a hash only add candidates, so the answer is the all-pairs one exactly.
class PlacedSpheres {
 public:
  explicit PlacedSpheres(double cell) : h_(cell) {}

  void add(const Eigen::Vector3d& c, double r) {
    cells_[key(cell_of(c.x()), cell_of(c.y()), cell_of(c.z()))].push_back(static_cast<int>(spheres_.size()));
    spheres_.push_back({c, r});
    r_max_ = std::max(r_max_, r);
  }

  // Whether a sphere at c of radius r overlaps a placed one: |c - c_o| < r + r_o.
  bool overlaps(const Eigen::Vector3d& c, double r) const {
    const auto reach = static_cast<std::int64_t>(std::ceil((r + r_max_) / h_));
    const std::int64_t i = cell_of(c.x()), j = cell_of(c.y()), k = cell_of(c.z());
    for (std::int64_t a = i - reach; a <= i + reach; ++a)
      for (std::int64_t b = j - reach; b <= j + reach; ++b)
        for (std::int64_t d = k - reach; d <= k + reach; ++d) {
          const auto it = cells_.find(key(a, b, d));
          if (it == cells_.end()) continue;
          for (int o : it->second)
            if ((spheres_[o].first - c).norm() < r + spheres_[o].second) return true;
        }
    return false;
  }

 private:
  std::int64_t cell_of(double x) const {  // clamped: a region of 1e300 m must not overflow the cast (cells then share)
    return static_cast<std::int64_t>(std::clamp(std::floor(x / h_), -4e18, 4e18));
  }
  static std::uint64_t key(std::int64_t i, std::int64_t j, std::int64_t k) {  // a 3-D hash (Teschner et al. 2003)
    return static_cast<std::uint64_t>(i) * 73856093u ^ static_cast<std::uint64_t>(j) * 19349663u ^ static_cast<std::uint64_t>(k) * 83492791u;
  }
  double h_, r_max_ = 0;
  std::vector<std::pair<Eigen::Vector3d, double>> spheres_;
  std::unordered_map<std::uint64_t, std::vector<int>> cells_;
};

}  // namespace

InsertionResult insert_bodies(World& w, const BodyTemplate& t, const Insertion& how) {
  if (t.spheres.empty() || !(t.mass > 0)) throw Error("an insertion template needs spheres and a positive mass");
  if ((how.hi - how.lo).minCoeff() <= 0) throw Error("the insertion region is empty (hi must exceed lo)");
  Rng rng{std::mt19937_64(how.seed)};
  InsertionResult res;
  // The largest scale a body can get, and the grid's cell from the largest sphere it can meet.
  const double s_max = !how.size_classes.empty() ? *std::max_element(how.size_classes.begin(), how.size_classes.end())
                                                 : 1 + 3 * how.size_sd;
  double r_max = 0;
  for (const auto& [c, r] : t.spheres) r_max = std::max(r_max, s_max * r);
  for (const auto& o : w.spheres) r_max = std::max(r_max, o.radius);
  PlacedSpheres placed_spheres(2 * r_max);
  const auto place_from = [&](std::size_t first) {  // where each sphere is as the world has it
    for (std::size_t i = first; i < w.spheres.size(); ++i) {
      const Body& ob = w.bodies[w.spheres[i].body];
      placed_spheres.add(ob.x + ob.q * w.spheres[i].offset, w.spheres[i].radius);
    }
  };
  place_from(0);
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
      // Drawn z, y, x in named steps: inside one constructor call the order is the compiler's
      // (GCC drew z first, clang x), so the same seed placed other bodies under clang.
      const double uz = rng.uniform(), uy = rng.uniform(), ux = rng.uniform();
      const Eigen::Vector3d p(lo.x() + ux * (hi.x() - lo.x()), lo.y() + uy * (hi.y() - lo.y()), lo.z() + uz * (hi.z() - lo.z()));
      const Eigen::Quaterniond q = how.random_orientation ? rng.rotation() : Eigen::Quaterniond::Identity();
      bool free = true;
      for (const auto& [c, r] : b.spheres)
        if (placed_spheres.overlaps(p + q * c, r)) {
          free = false;
          break;
        }
      if (!free) continue;
      const std::size_t first = w.spheres.size();
      const int id = add_body(w, b.spheres, b.mass, b.inertia, how.material, p, q);
      place_from(first);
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
