// The layouts a fit ends on: never below its greedy start; breakable clumps (spheres that touch
// but do not overlap), with one radius or many; and -n auto's rules for where it stops.
#include "clumpkit/shape/clump.hpp"
#include "clumpkit/shape/clump_metrics.hpp"
#include "clumpkit/shape/fit_auto.hpp"
#include "clumpkit/shape/fit_clump.hpp"
#include "clumpkit/shape/mesh_io.hpp"
#include "clumpkit/shape/mesh_properties.hpp"
#include "clumpkit/shape/seed_shapes.hpp"
#include "clumpkit/shape/sphere_union.hpp"
#include "support/run_command.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

#include <numbers>

using namespace clumpkit;
using namespace clumpkit::shape;

namespace {
constexpr double mm = 1e-3, pi = std::numbers::pi;

FitOptions quick() { return test::quick_fit(); }

Mesh ellipsoid() {
  SeedShape s;
  s.length = 3 * mm, s.width = 1.8 * mm, s.thickness = 1.5 * mm;
  return make_seed(s, {48, 32});
}

double precision_of(const std::vector<Sphere>& spheres, const Mesh& mesh) {
  return clump_metrics(canonical_clump(spheres), mesh).precision;
}
}  // namespace

// The fit keeps the most precise of its polished layouts and the greedy start as it is, so on
// the fit's samples it is never below the greedy cover; on the exact union (clump_metrics, no
// samples) it may differ by the samples' noise only.
TEST(FitLayouts, APolishedFitIsNeverBelowItsGreedyStart) {
  for (const char* name : {"meshes/sesame.stl", "meshes/rice.stl", "meshes/soybean.stl"}) {
    const Mesh mesh = load_mesh(test::source_path(name));
    const ClumpFitter fitter(mesh, quick());
    for (int n : {4, 12}) {
      const FitResult fit = fitter.fit(n), greedy = fitter.greedy(n);
      EXPECT_EQ(greedy.start, 3);
      EXPECT_EQ(greedy.spheres.size(), static_cast<std::size_t>(n));
      EXPECT_GE(fit.sample_precision, greedy.sample_precision) << name << " N = " << n;
      EXPECT_GE(precision_of(fit.spheres, mesh), precision_of(greedy.spheres, mesh) - 0.01) << name << " N = " << n;
      EXPECT_LE(fit.max_protrusion, fit.containment_tolerance * (1 + 1e-6)) << name << " N = " << n;
    }
  }
}

// A breakable clump: no two spheres overlap, so the union's volume and inertia are the sums of
// the spheres' (the closed form every DEM code uses), and a bond that breaks loses no volume.
TEST(FitLayouts, NoOverlapSpheresTouchButNeverOverlapAndTheUnionIsTheirSum) {
  const Mesh mesh = ellipsoid();
  FitOptions o = quick();
  o.no_overlap = true;
  const FitResult r = fit_clump(mesh, 10, o);
  ASSERT_EQ(r.spheres.size(), 10u);
  for (std::size_t i = 0; i < r.spheres.size(); ++i)
    for (std::size_t j = i + 1; j < r.spheres.size(); ++j)
      EXPECT_LE(r.spheres[i].radius + r.spheres[j].radius, (r.spheres[i].centre - r.spheres[j].centre).norm()) << i << " " << j;
  EXPECT_LE(r.largest_overlap, 0);
  const UnionProperties u = union_properties(r.spheres), sum = sum_of_spheres_properties(r.spheres);
  double v = 0;
  for (const auto& s : r.spheres) v += 4.0 / 3 * pi * std::pow(s.radius, 3);
  EXPECT_NEAR(u.volume / v, 1, 1e-6);
  EXPECT_NEAR(sum.volume / v, 1, 1e-12);
  EXPECT_LT((u.inertia - sum.inertia).norm() / sum.inertia.norm(), 1e-5);
  // A packing of disjoint balls fills less than the greedy cover of overlapping ones, but not far less.
  const double p = precision_of(r.spheres, mesh);
  EXPECT_GT(p, 0.5);
  EXPECT_LT(p, precision_of(ClumpFitter(mesh, quick()).greedy(10).spheres, mesh));
  EXPECT_NE(r.algorithm.find("no overlap"), std::string::npos) << r.algorithm;
}

TEST(FitLayouts, OneRadiusForEverySphereWithAndWithoutOverlap) {
  const Mesh mesh = ellipsoid();
  for (bool disjoint : {false, true}) {
    FitOptions o = quick();
    o.radius = 0.3 * mm;
    o.no_overlap = disjoint;
    const ClumpFitter fitter(mesh, o);
    EXPECT_EQ(fitter.min_radius_for(8), o.radius);
    const FitResult r = fitter.fit(8);
    ASSERT_EQ(r.spheres.size(), 8u);
    for (const auto& s : r.spheres) EXPECT_DOUBLE_EQ(s.radius, o.radius);
    EXPECT_LE(r.max_protrusion, r.containment_tolerance * (1 + 1e-6)) << "disjoint " << disjoint;
    if (disjoint) {
      EXPECT_LE(r.largest_overlap, 0);
    }
  }
  // More disjoint balls than the body holds: refused, with the count that fits and the fix.
  FitOptions o = quick();
  o.radius = 0.6 * mm;
  o.no_overlap = true;
  test::expect_error([&] { ClumpFitter(mesh, o).fit(12); }, "without overlapping");
  o.min_radius = 0.2 * mm;
  test::expect_error([&] { ClumpFitter(mesh, o); }, "not both");
}

// Inside containment bounds the precision by the reach of the smallest spheres allowed: a
// target above it is said, and the climb ends by its other rules (the gain per added sphere, the
// largest count, or a count with no room).
TEST(FitLayouts, AutoCountSaysATargetBeyondTheReachAndStopsOnTheGainPerSphere) {
  const Mesh mesh = load_mesh(test::source_path("meshes/sesame.stl"));
  FitOptions o = quick();
  o.min_radius = 0.3 * mm;  // thicker than the rim: much of the volume out of reach
  const ClumpFitter fitter(mesh, o);
  AutoFitOptions a;
  a.max_spheres = 40;
  const AutoFit fit = fit_to_precision(fitter, 0.99, a);
  EXPECT_TRUE(fit.target_beyond_reach);
  EXPECT_LT(fit.reach_bound, 0.99);
  EXPECT_FALSE(fit.reached);
  EXPECT_LE(fit.precision, fit.reach_bound + 0.01);  // P <= the reach, up to the samples' noise
  EXPECT_TRUE(fit.rule == "gain per sphere" || fit.rule == "largest count" || fit.rule == "no room") << fit.rule;
  EXPECT_FALSE(fit.stopped.empty());
}
