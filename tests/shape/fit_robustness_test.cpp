// The fitter on shapes the seeds never show it (issue 15): compact and hollow shapes under the
// default minimum radius, the containment it promises, meshes of several solids, and -n auto.
#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump.hpp"
#include "clumpkit/shape/clump_document.hpp"
#include "clumpkit/shape/clump_metrics.hpp"
#include "clumpkit/shape/fit_auto.hpp"
#include "clumpkit/shape/fit_clump.hpp"
#include "clumpkit/shape/mesh_properties.hpp"
#include "clumpkit/shape/mesh_split.hpp"
#include "clumpkit/shape/seed_shapes.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

#include <set>

using namespace clumpkit;
using namespace clumpkit::shape;

namespace {
constexpr double mm = 1e-3;

FitOptions quick() { return test::quick_fit(); }

// Regular tetrahedron, corners (+-1 mm): extent 2 mm along every principal axis, so T/4 = 0.5 mm,
// but its inradius is 0.577 mm: hardly any point lies 0.5 mm deep.
Mesh tetrahedron() {
  Mesh tet;
  tet.vertices = {{mm, mm, mm}, {mm, -mm, -mm}, {-mm, mm, -mm}, {-mm, -mm, mm}};
  tet.faces = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  if (mesh_properties(tet).volume < 0) flip_orientation(tet);
  return tet;
}

// The largest protrusion max_i (r_i - d(c_i)) over r_eq, by the metrics' exact distance.
double protrusion(const FitResult& r, const Mesh& m) {
  return clump_metrics(canonical_clump(r.spheres), m).max_protrusion;
}
}  // namespace

// Bug 1: T/4 left 1-6 candidate balls in a compact shape, so N = 10 was refused.
TEST(FitRobustness, CompactShapeFitsAnyCountWithALoweredDefaultRadius) {
  const Mesh tet = tetrahedron();
  const ClumpFitter fitter(tet, quick());
  const FitResult r = fitter.fit(40);
  ASSERT_EQ(r.spheres.size(), 40u);
  EXPECT_NEAR(r.default_min_radius, 0.5 * mm, 1e-9);
  EXPECT_LT(r.min_radius, r.default_min_radius);  // lowered, and said
  EXPECT_GT(r.min_radius, 0.05 * mm);
  for (const auto& s : r.spheres) EXPECT_GE(s.radius, r.min_radius * (1 - 1e-12));
  EXPECT_GT(clump_metrics(canonical_clump(r.spheres), tet).precision, 0.3);
  // A tetrahedron's corners are out of reach of T/4 balls: even for one sphere the default is
  // lowered until balls that large reach 90 % of it, or to the floor of two sample spacings
  // (here: 0.16 mm, where 40 spheres also sit); more spheres never raise it.
  const double r1 = fitter.min_radius_for(1);
  EXPECT_LT(r1, r.default_min_radius);
  EXPECT_TRUE(fitter.reach(r1) >= 0.9 || r1 == r.min_radius) << r1 << " reaches " << fitter.reach(r1);
  EXPECT_GE(r1, r.min_radius);
}

// Bug 1: a thick-walled hollow ball (T/4 = 0.5 mm, wall 0.4 mm) was refused outright.
TEST(FitRobustness, HollowShapeFitsWithTheDefaultRadius) {
  const Mesh m = transformed(test::hollow_ball(1, 0.6), Eigen::Matrix3d::Identity() * mm, Eigen::Vector3d::Zero());
  const ClumpFitter fitter(m, quick());
  const FitResult r = fitter.fit(12);
  EXPECT_LE(r.min_radius, 0.2 * mm + r.containment_tolerance);  // the wall holds balls of radius 0.2 mm
  EXPECT_LE(protrusion(r, m) * mesh_properties(m).equivalent_diameter / 2,
            r.containment_tolerance * (1 + 1e-9));
}

// Bug 1: a bone's shaft is thinner than T/4 (a quarter of the knobs' diameter): spheres of T/4
// reach 80 % of its volume, so the default is lowered until they reach 90 %.
TEST(FitRobustness, AThinShaftLowersTheDefaultRadiusUntilItCanBeReached) {
  const Mesh bone = transformed(test::dumbbell(), Eigen::Matrix3d::Identity() * mm, Eigen::Vector3d::Zero());
  const ClumpFitter fitter(bone, quick());
  const double t4 = 0.25 * mesh_properties(bone).dimensions.thickness;
  EXPECT_LT(fitter.reach(t4), 0.85);
  const double r = fitter.min_radius_for(1);
  EXPECT_LT(r, 0.36 * mm);  // the shaft's radius 0.35 mm plus the tolerance
  EXPECT_GE(fitter.reach(r), 0.9);
  // A sesame's T/4 spheres reach most of its volume (94 % of the shipped mesh), its thin rim the
  // rest: the default is lowered in x0.8 steps while each reaches 1 % more, not below T/8.
  const Mesh sesame = make_seed(seed_defaults(SeedKind::sesame), {60, 40});
  const ClumpFitter s(sesame, quick());
  const double T4 = 0.25 * mesh_properties(sesame).dimensions.thickness, chosen = s.min_radius_for(28);
  EXPECT_GE(chosen, 0.5 * T4 * (1 - 1e-12));
  EXPECT_LE(chosen, T4);
  for (double r = T4; r > chosen * (1 + 1e-9); r *= 0.8)
    EXPECT_GE(s.reach(0.8 * r) - s.reach(r), s.options().reach_step_gain) << "a step below " << r << " gained too little";
  if (0.8 * chosen >= 0.5 * T4) {
    EXPECT_LT(s.reach(0.8 * chosen) - s.reach(chosen), s.options().reach_step_gain) << "lowered too little";
  }
}

// Bug 1: a radius the user gives is kept, and the refusal says which radius would fit.
TEST(FitRobustness, AGivenRadiusIsKeptAndTheRefusalNamesIt) {
  FitOptions o = quick();
  o.min_radius = 0.45 * mm;
  const ClumpFitter fitter(tetrahedron(), o);
  EXPECT_EQ(fitter.min_radius_for(10), o.min_radius);
  test::expect_error([&] { fitter.fit(200); }, "the minimum radius 0.45 mm");
}

// Bug 2: a sphere held at the minimum radius stuck out past the tolerance, silently.
namespace {
void expect_contained(const Mesh& mesh, int n, double min_radius /* 0: default */) {
  FitOptions o = quick();
  o.min_radius = min_radius;
  const FitResult r = fit_clump(mesh, n, o);
  const double r_eq = mesh_properties(mesh).equivalent_diameter / 2;
  EXPECT_LE(r.max_protrusion, r.containment_tolerance * (1 + 1e-9)) << n;
  EXPECT_LE(protrusion(r, mesh) * r_eq, r.containment_tolerance * (1 + 1e-9)) << n;
  for (const auto& s : r.spheres) EXPECT_GE(s.radius, r.min_radius * (1 - 1e-12));
}
}  // namespace

TEST(FitRobustness, InsideContainmentIsKeptInATetrahedronAtAGivenMinimumRadius) {
  expect_contained(tetrahedron(), 12, 0.3 * mm);
}

// The seeds at 20-30 spheres: the thin rims hold spheres at the minimum radius.
TEST(FitRobustness, InsideContainmentIsKeptInSeedsEvenAtTheMinimumRadius) {
  expect_contained(make_seed(seed_defaults(SeedKind::sesame), {60, 40}), 28, 0);
  expect_contained(make_seed(seed_defaults(SeedKind::rice), {60, 40}), 20, 0);
  expect_contained(make_seed(seed_defaults(SeedKind::wheat), {60, 40}), 30, 0.9 * mm);
}

// Bug 3: two separate solids are two particles; a cavity is part of its solid.
TEST(FitRobustness, SeveralSolidsAreRefusedUnlessAllowed) {
  const Mesh two = test::joined(test::ball(1 * mm), test::ball(0.8 * mm, {3.5 * mm, 0, 0}));
  EXPECT_EQ(split_solids(two).size(), 2u);
  EXPECT_EQ(split_solids(test::hollow_ball(1, 0.6)).size(), 1u);
  EXPECT_EQ(split_solids(test::joined(test::hollow_ball(1, 0.6), test::ball(0.3, {5, 0, 0}))).size(), 2u);
  EXPECT_NEAR(mesh_properties(split_solids(two)[0]).volume, mesh_properties(test::ball(1 * mm)).volume, 1e-15);
  test::expect_error([&] { ClumpFitter(two, quick()); }, "2 separate solids");
  FitOptions o = quick();
  o.allow_components = true;
  const FitResult r = fit_clump(two, 8, o);
  EXPECT_EQ(sphere_groups(r.spheres), 2);
  const ClumpDocument doc = make_clump_document(two, r.spheres, {}, {});
  EXPECT_EQ(doc.metrics->sphere_groups, 2);
  bool said = false;
  for (const auto& n : doc.notes) said = said || n.find("2 separate groups") != std::string::npos;
  EXPECT_TRUE(said);
  EXPECT_EQ(sphere_groups({{{0, 0, 0}, 1}, {{2, 0, 0}, 1}, {{5, 0, 0}, 1}}), 2);  // touching joins
}

// Bug 4: -n auto fits each count once, and keeps the best fit when the target is out of reach.
TEST(FitRobustness, AutoCountIsCachedAndKeepsTheBestWhenTheTargetIsOutOfReach) {
  // A faceted ball is fitted by one sphere: more add almost nothing, so the gain per added sphere
  // falls below the least worth its spheres short of 0.9999. A tetrahedron (inradius 0.577 mm) holds only one or two balls of 0.54 mm:
  // the climb reaches a count that does not fit. Either way the best fit found comes back,
  // nothing is thrown.
  struct Case {
    Mesh mesh;
    double r_min, target;
    const char* stop;
  };
  for (const Case& c : {Case{test::ball(1 * mm), 0, 0.9999, "gained per added sphere"}, Case{tetrahedron(), 0.54 * mm, 0.99, "do not fit"}}) {
    FitOptions o = quick();
    o.min_radius = c.r_min;
    const ClumpFitter fitter(c.mesh, o);
    const AutoFit a = fit_to_precision(fitter, c.target);
    EXPECT_FALSE(a.reached);
    ASSERT_FALSE(a.tried.empty());
    EXPECT_NE(a.stopped.find(c.stop), std::string::npos) << a.stopped;
    if (std::string(c.stop) == "do not fit") {
      EXPECT_FALSE(a.tried.back().error.empty()) << a.stopped;
    }
    std::set<int> counts;
    double best = 0;
    for (const auto& t : a.tried) {
      EXPECT_TRUE(counts.insert(t.spheres).second) << "N = " << t.spheres << " fitted twice";
      best = std::max(best, t.precision);
    }
    EXPECT_EQ(a.precision, best);  // the best fit found, not the last
    EXPECT_EQ(static_cast<int>(a.fit.spheres.size()), a.spheres);
  }
}

TEST(FitRobustness, AutoCountFindsTheSmallestCountThatReachesTheTarget) {
  SeedShape s;
  s.length = 3 * mm, s.width = 2 * mm, s.thickness = 1.5 * mm;
  const Mesh m = make_seed(s, {48, 32});
  const ClumpFitter fitter(m, quick());
  const AutoFit a = fit_to_precision(fitter, 0.85);
  ASSERT_TRUE(a.reached) << a.stopped;
  EXPECT_GE(a.precision, 0.85);
  std::set<int> counts;
  for (const auto& t : a.tried) {
    EXPECT_TRUE(counts.insert(t.spheres).second) << "N = " << t.spheres << " fitted twice";
    if (t.spheres == a.spheres - 1) {
      EXPECT_LT(t.precision, 0.85);
    }
  }
  EXPECT_TRUE(counts.count(a.spheres - 1)) << "the count below the answer was not tried";
}

TEST(FitRobustness, OpenMeshVolumeDoesNotDependOnWhereItLies) {
  Mesh m = test::box(1, 2, 3);
  m.faces.pop_back();  // half of one face: a triangular hole
  const double v = enclosed_volume(m);
  EXPECT_NEAR(v, 6, 1e-12);
  const Mesh far = transformed(m, Eigen::Matrix3d::Identity(), Eigen::Vector3d(100, -50, 7));
  EXPECT_NEAR(enclosed_volume(far), v, 1e-9);
  EXPECT_GT(std::abs(signed_volume(far) - v), 1);  // the plain sum depends on the origin
}
