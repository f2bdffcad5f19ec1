#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump.hpp"
#include "clumpkit/shape/clump_document.hpp"
#include "clumpkit/shape/clump_metrics.hpp"
#include "clumpkit/shape/fit_clump.hpp"
#include "clumpkit/shape/mesh_properties.hpp"
#include "clumpkit/shape/seed_shapes.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <numbers>

using namespace clumpkit;
using namespace clumpkit::shape;

namespace {
constexpr double mm = 1e-3;

Mesh ellipsoid(double L, double W, double T) {
  SeedShape s;
  s.length = L * mm, s.width = W * mm, s.thickness = T * mm;
  return make_seed(s, {48, 32});
}

FitOptions quick() { return test::quick_fit(); }
}  // namespace

TEST(FitClump, EllipsoidInsideContainment) {
  const Mesh m = ellipsoid(3, 2.25, 1.5);
  FitOptions o = quick();
  o.min_radius = 0.2 * mm;
  const FitResult r = fit_clump(m, 12, o);
  ASSERT_EQ(r.spheres.size(), 12u);
  for (const auto& s : r.spheres) EXPECT_GE(s.radius, o.min_radius - 1e-15);
  const Clump c = canonical_clump(r.spheres);
  const ClumpMetrics met = clump_metrics(c, m);
  EXPECT_GT(met.precision, 0.88);
  EXPECT_GT(met.inside_fraction, 0.99);  // inside: only the 1 % r_eq tolerance may stick out
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(met.inertia_ratio_mass_matched[k], 1, 0.1) << k;
  EXPECT_LT(met.com_offset, 0.02);
  EXPECT_GT(r.evaluations, 10);
}

TEST(FitClump, FreeContainmentMatchesVolumeBetter) {
  const Mesh m = ellipsoid(3, 2.25, 1.5);
  FitOptions o = quick();
  o.containment = Containment::free;
  const ClumpMetrics free = clump_metrics(canonical_clump(fit_clump(m, 12, o).spheres), m);
  o.containment = Containment::inside;
  const ClumpMetrics inside = clump_metrics(canonical_clump(fit_clump(m, 12, o).spheres), m);
  EXPECT_GT(free.volume_ratio, inside.volume_ratio);
  EXPECT_LT(std::abs(free.volume_ratio - 1), 0.06);
  EXPECT_GT(free.precision, 0.88);
}

TEST(FitClump, MoreSpheresFitTheSesameBetter) {
  const Mesh m = make_seed(seed_defaults(SeedKind::sesame), {60, 40});
  const ClumpFitter fitter(m, quick());
  const double p4 = clump_metrics(canonical_clump(fitter.fit(4).spheres), m).precision;
  const double p15 = clump_metrics(canonical_clump(fitter.fit(15).spheres), m).precision;
  EXPECT_GT(p15, p4 + 0.05);
  EXPECT_GT(p15, 0.72);  // inside containment, r_min = T/4: the thin rim and the tip stay empty
}

TEST(FitClump, SameSeedSameClump) {
  const Mesh m = ellipsoid(3, 2, 1);
  const FitResult a = fit_clump(m, 6, quick());
  const FitResult b = fit_clump(m, 6, quick());
  ASSERT_EQ(a.spheres.size(), b.spheres.size());
  for (std::size_t i = 0; i < a.spheres.size(); ++i) {
    EXPECT_EQ(a.spheres[i].centre, b.spheres[i].centre);
    EXPECT_EQ(a.spheres[i].radius, b.spheres[i].radius);
  }
  EXPECT_EQ(a.objective, b.objective);
}

TEST(FitClump, TheClumpDoesNotDependOnTheThreadCount) {
  const Mesh m = ellipsoid(3, 2, 1);
  FitOptions o = quick();
  o.threads = 1;
  const FitResult one = fit_clump(m, 6, o);
  o.threads = 2;
  const FitResult two = fit_clump(m, 6, o);
  ASSERT_EQ(one.spheres.size(), two.spheres.size());
  for (std::size_t i = 0; i < one.spheres.size(); ++i) {
    EXPECT_EQ(one.spheres[i].centre, two.spheres[i].centre);
    EXPECT_EQ(one.spheres[i].radius, two.spheres[i].radius);
  }
  EXPECT_EQ(one.objective, two.objective);
  EXPECT_EQ(one.start, two.start);
  EXPECT_EQ(one.evaluations, two.evaluations);
}

// With the soft edge ending at one sample spacing, overlapping edges read the gaps between
// neighbouring spheres as covered, and a 2 : 1.2 : 1 ellipsoid fitted worse with more spheres
// (inside: 0.976 at N = 30, 0.961 at N = 60 with the default samples).
TEST(FitClump, MoreSpheresDoNotFitAnEllipsoidWorse) {
  const Mesh m = ellipsoid(2, 1.2, 1);
  const ClumpFitter fitter(m, quick());
  const double p20 = clump_metrics(canonical_clump(fitter.fit(20).spheres), m).precision;
  const double p40 = clump_metrics(canonical_clump(fitter.fit(40).spheres), m).precision;
  EXPECT_GT(p40, p20 + 0.003) << "P(20) " << p20 << ", P(40) " << p40;
}

TEST(FitClump, BadRequestsAreRefused) {
  const Mesh m = ellipsoid(3, 2, 1);
  const ClumpFitter fitter(m, quick());
  test::expect_error([&] { fitter.fit(0); }, "sphere count 0 is out of range; use 1 to 1000");
  test::expect_error([&] { fitter.fit(100000); }, "sphere count 100000 is out of range");
  FitOptions o = quick();
  o.min_radius = 0.6 * mm;  // more than T/2 = 0.5 mm
  try {
    ClumpFitter f(m, o);
    FAIL() << "a minimum radius over T/2 was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("more than half the mesh thickness"), std::string::npos) << e.what();
  }
}

TEST(FitClump, NoSphereFitsARegularTetrahedronWithTooLargeAMinimumRadius) {
  // Regular tetrahedron (+-1 corners): extent 2 along each principal axis, so T/2 = 1, but its
  // inradius is only edge/(2 sqrt 6) = 0.577.
  Mesh tet;
  tet.vertices = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  tet.faces = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  if (mesh_properties(tet).volume < 0) flip_orientation(tet);
  FitOptions o = quick();
  o.min_radius = 0.9;
  try {
    ClumpFitter f(tet, o);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no sphere of radius"), std::string::npos) << e.what();
  }
}

TEST(FitClump, OpenMeshIsRefused) {
  Mesh m = ellipsoid(3, 2, 1);
  m.faces.pop_back();
  test::expect_error([&] { ClumpFitter(m, quick()); }, "not a closed solid (fix it with `clumpkit mesh repair`)");
}

TEST(CanonicalClump, FrameIsPrincipalAndRoundTrips) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  std::vector<Sphere> s;
  for (auto [x, y, r] : {std::array<double, 3>{0, 0, 1}, {1.2, 0.1, 0.7}, {-0.9, 0.3, 0.5}, {0.2, 0.8, 0.4}})
    s.push_back({R * Eigen::Vector3d(x, y, 0.1 * x) + Eigen::Vector3d(5, 6, 7), r});
  const Clump c = canonical_clump(s);
  const UnionProperties body = union_properties(c.spheres);
  EXPECT_LT(body.centroid.norm(), 1e-8);
  EXPECT_NEAR(body.inertia(0, 1) / body.inertia(2, 2), 0, 1e-8);
  EXPECT_NEAR(body.inertia(1, 2) / body.inertia(2, 2), 0, 1e-8);
  EXPECT_LE(body.inertia(0, 0), body.inertia(1, 1));
  EXPECT_LE(body.inertia(1, 1), body.inertia(2, 2));
  EXPECT_NEAR(c.rotation.determinant(), 1, 1e-12);
  const auto back = mesh_frame_spheres(c);
  for (std::size_t i = 0; i < s.size(); ++i) EXPECT_LT((back[i].centre - s[i].centre).norm(), 1e-12);
}

TEST(ClumpMetrics, OneSphereInABoxAgainstClosedForms) {
  // Sphere r = 0.4 centred in the unit cube: |C ∩ T| = |C|, coverage = (4/3 pi r^3) / 1.
  const Mesh box = test::box(1, 1, 1);
  const Clump c = canonical_clump({{{0.5, 0.5, 0.5}, 0.4}});
  const ClumpMetrics m = clump_metrics(c, box);
  const double v = 4.0 / 3 * std::numbers::pi * 0.064;
  EXPECT_NEAR(m.inside_fraction, 1, 1e-12);
  EXPECT_NEAR(m.coverage, v, 2e-4);
  EXPECT_NEAR(m.precision, v, 2e-4);  // 1 - (1 - v)
  EXPECT_NEAR(m.volume_ratio, v, 1e-8);
  EXPECT_NEAR(m.com_offset, 0, 1e-9);
  // Farthest surface point: a corner, sqrt(3)/2 - 0.4 from the sphere; r_eq = (3/(4 pi))^(1/3).
  const double corner = (std::sqrt(0.75) - 0.4) / std::cbrt(3 / (4 * std::numbers::pi));
  EXPECT_LE(m.surface_deviation_max, corner + 1e-12);
  EXPECT_GT(m.surface_deviation_max, 0.9 * corner);
}

TEST(ClumpMetrics, RayleighTimeStep) {
  // T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766): R 0.25 mm, rho 1019, G 1e7, nu 0.3.
  EXPECT_NEAR(rayleigh_time_step(0.25e-3, 1019, 1e7, 0.3), 8.5660e-6, 1e-9);
}

TEST(ClumpDocument, PaperDensityInconsistencyIsSaid) {
  ClumpDocument doc;
  doc.clump = canonical_clump({{{0, 0, 0}, 0.8e-3}});
  apply_mass(doc, 2.6491e-9, {2.70e-6, 603});
  ASSERT_EQ(doc.notes.size(), 1u);
  EXPECT_NE(doc.notes[0].find("1019"), std::string::npos) << doc.notes[0];
  EXPECT_NE(doc.notes[0].find("1.69"), std::string::npos) << doc.notes[0];
  EXPECT_NEAR(doc.clump.mass(), 2.70e-6, 1e-15);  // the mass is kept
  ClumpDocument quiet;
  quiet.clump = doc.clump;
  apply_mass(quiet, 2.6491e-9, {2.70e-6, 1019});
  EXPECT_TRUE(quiet.notes.empty());
}
