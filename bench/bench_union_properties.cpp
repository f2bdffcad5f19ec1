// Union-of-spheres mass properties: clumpkit's exact slices against Monte Carlo sampling of
// the bounding box (what LIGGGHTS does, ntry 1e6), on the same clumps, timed in one run.
#include "clumpkit/shape/sphere_union.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <random>

using namespace clumpkit::shape;
using Clock = std::chrono::steady_clock;

namespace {

// A chain-like clump of n spheres along x with random radii and offsets, like a seed clump.
std::vector<Sphere> seed_like(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Sphere> s;
  for (int i = 0; i < n; ++i)
    s.push_back({{1.6 * u(rng), 0.9 * u(rng), 0.2 * u(rng)}, 0.35 + 0.12 * u(rng)});
  return s;
}

double monte_carlo_volume(const std::vector<Sphere>& s, int samples) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& b : s) {
    lo = lo.cwiseMin(b.centre - Eigen::Vector3d::Constant(b.radius));
    hi = hi.cwiseMax(b.centre + Eigen::Vector3d::Constant(b.radius));
  }
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  long in = 0;
  for (int k = 0; k < samples; ++k) {
    const Eigen::Vector3d p(lo.x() + u(rng) * (hi.x() - lo.x()), lo.y() + u(rng) * (hi.y() - lo.y()),
                            lo.z() + u(rng) * (hi.z() - lo.z()));
    for (const auto& b : s)
      if ((p - b.centre).squaredNorm() <= b.radius * b.radius) {
        ++in;
        break;
      }
  }
  return (hi - lo).prod() * in / samples;
}

template <class F>
double seconds(F&& f, int repeats) {
  const auto t0 = Clock::now();
  for (int r = 0; r < repeats; ++r) f();
  return std::chrono::duration<double>(Clock::now() - t0).count() / repeats;
}

}  // namespace

int main() {
  fmt::print("| spheres | exact-slice time (ms) | error bound | Monte Carlo 1e6 time (ms) | MC relative error | time ratio MC/ours |\n");
  fmt::print("|---|---|---|---|---|---|\n");
  for (int n : {3, 9, 15, 28, 30}) {
    const auto s = seed_like(n, 7 + n);
    UnionProperties p;
    const double t_ours = seconds([&] { p = union_properties(s); }, 20);
    double v_mc = 0;
    const double t_mc = seconds([&] { v_mc = monte_carlo_volume(s, 1000000); }, 2);
    fmt::print("| {} | {:.2f} | {:.1e} | {:.1f} | {:.1e} | {:.1f} |\n", n, 1e3 * t_ours, p.relative_error, 1e3 * t_mc,
               std::abs(v_mc / p.volume - 1), t_mc / t_ours);
  }
}
