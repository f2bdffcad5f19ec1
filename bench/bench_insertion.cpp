// Placing the seeds of a pile: insert_bodies (trials tested against the placed spheres on a grid)
// against the all-pairs test it replaced (every trial against every sphere placed), on the
// laboratory box's charge of the paper's 9-sphere seed, timed in one run; both must place the
// same bodies in the same places. Usage: bench_insertion CLUMP.json [SCALE ...] (default 0.4 0.6 1.0)
#include "clumpkit/dem/engine/insertion.hpp"
#include "clumpkit/dem/piling/piling.hpp"
#include "clumpkit/shape/clump_file.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <random>
#include <string>

using namespace clumpkit;
using Clock = std::chrono::steady_clock;

namespace {

// The all-pairs placement, as insert_bodies was: the same random trials, each tested against
// every sphere in the world. A reference, kept here only to time it.
int insert_all_pairs(dem::World& w, const dem::BodyTemplate& t, const dem::Insertion& how) {
  std::mt19937_64 e(how.seed);
  const auto uniform = [&] { return static_cast<double>(e() >> 11) * 0x1.0p-53; };
  int inserted = 0;
  for (int k = 0; k < how.count; ++k) {
    const auto n = how.size_classes.size();
    const double s = how.size_classes[std::min(n - 1, static_cast<std::size_t>(uniform() * static_cast<double>(n)))];
    const dem::BodyTemplate b = t.scaled(s);
    const double R = b.bounding_radius();
    const Eigen::Vector3d lo = how.lo + Eigen::Vector3d::Constant(R), hi = how.hi - Eigen::Vector3d::Constant(R);
    bool placed = false;
    for (int attempt = 0; attempt < how.max_attempts_per_body && !placed; ++attempt) {
      const double uz = uniform(), uy = uniform(), ux = uniform();  // insert_bodies' order
      const Eigen::Vector3d p(lo.x() + ux * (hi.x() - lo.x()), lo.y() + uy * (hi.y() - lo.y()), lo.z() + uz * (hi.z() - lo.z()));
      const double u1 = uniform(), u2 = 2 * std::numbers::pi * uniform(), u3 = 2 * std::numbers::pi * uniform();
      const double a = std::sqrt(1 - u1), c = std::sqrt(u1);
      const Eigen::Quaterniond q(c * std::cos(u3), a * std::sin(u2), a * std::cos(u2), c * std::sin(u3));
      bool free = true;
      for (const auto& [centre, r] : b.spheres) {
        const Eigen::Vector3d pc = p + q * centre;
        for (const auto& o : w.spheres) {
          const dem::Body& ob = w.bodies[o.body];
          if ((ob.x + ob.q * o.offset - pc).norm() < r + o.radius) {
            free = false;
            break;
          }
        }
        if (!free) break;
      }
      if (!free) continue;
      dem::add_body(w, b.spheres, b.mass, b.inertia, how.material, p, q);
      placed = true;
    }
    if (!placed) break;
    ++inserted;
  }
  return inserted;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    fmt::print(stderr, "usage: bench_insertion CLUMP.json [SCALE ...]\n");
    return 2;
  }
  const shape::ClumpDocument doc = shape::read_clump_file(argv[1]);
  std::vector<double> scales;
  for (int i = 2; i < argc; ++i) scales.push_back(std::atof(argv[i]));
  if (scales.empty()) scales = {0.4, 0.6, 1.0};
  fmt::print("{:>6} {:>7} {:>9} {:>12} {:>12} {:>8}  same places\n", "scale", "seeds", "spheres", "grid s", "all-pairs s", "ratio");
  for (const double scale : scales) {
    dem::PilingConfig c = dem::piling_preset("study", "preset");
    dem::set_box_scale(c, scale, "scale");
    const dem::PilingPlan plan = dem::plan_piling(c, doc.clump);
    dem::Insertion how;  // the pile's charge: above the plates, the box's length and width
    how.lo = {0, 0, c.divider()};
    how.hi = {c.L(), c.W(), plan.insert_top};
    how.count = plan.bodies;
    how.size_classes = dem::size_class_scales(c);
    how.seed = c.seed;
    const dem::BodyTemplate t = dem::body_template(doc.clump);
    dem::World grid, pairs;
    grid.materials.resize(1), pairs.materials.resize(1);
    auto t0 = Clock::now();
    const int placed = dem::insert_bodies(grid, t, how).inserted;
    const double grid_s = std::chrono::duration<double>(Clock::now() - t0).count();
    t0 = Clock::now();
    const int placed_pairs = insert_all_pairs(pairs, t, how);
    const double pairs_s = std::chrono::duration<double>(Clock::now() - t0).count();
    bool same = placed == placed_pairs && grid.bodies.size() == pairs.bodies.size();
    for (std::size_t i = 0; same && i < grid.bodies.size(); ++i)
      same = grid.bodies[i].x == pairs.bodies[i].x && grid.bodies[i].q.coeffs() == pairs.bodies[i].q.coeffs();
    fmt::print("{:>6.2f} {:>7} {:>9} {:>12.3f} {:>12.3f} {:>8.0f}  {}\n", scale, placed, grid.spheres.size(), grid_s, pairs_s,
               pairs_s / grid_s, same ? "yes" : "NO");
    if (!same) return 1;
  }
  return 0;
}
