#include "clumpkit/error.hpp"
#include "clumpkit/progress.hpp"
#include "clumpkit/shape/sphere_union.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <omp.h>

#include <cmath>
#include <numbers>
#include <random>

using namespace clumpkit;
using namespace clumpkit::shape;

namespace {
constexpr double pi = std::numbers::pi;

// Independent reference for spheres centred on the x-axis: the slice at x is the largest of
// the concentric disks, rho(x) = max_i sqrt(r_i^2 - (x - x_i)^2); composite Simpson in x.
// V = ∫ pi rho^2, I_axis = ∫ pi rho^4 / 2, I_perp = ∫ pi rho^4 / 4 + pi rho^2 (x - xc)^2.
struct AxisymmetricRef { double v, xc, i_axis, i_perp; };
AxisymmetricRef axisymmetric(const std::vector<std::pair<double, double>>& xr) {
  double lo = 1e300, hi = -1e300;
  for (auto [x, r] : xr) lo = std::min(lo, x - r), hi = std::max(hi, x + r);
  const int n = 400000;
  const double h = (hi - lo) / n;
  double v = 0, m1 = 0, m2 = 0, q = 0;
  for (int k = 0; k <= n; ++k) {
    const double x = lo + k * h;
    double rho2 = 0;
    for (auto [xi, r] : xr) rho2 = std::max(rho2, r * r - (x - xi) * (x - xi));
    const double w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
    v += w * pi * rho2, m1 += w * pi * rho2 * x, m2 += w * pi * rho2 * x * x, q += w * pi * rho2 * rho2;
  }
  v *= h / 3, m1 *= h / 3, m2 *= h / 3, q *= h / 3;
  const double xc = m1 / v;
  return {v, xc, q / 2, q / 4 + (m2 - v * xc * xc)};
}

void expect_rel(double got, double want, double tol, const char* what) {
  EXPECT_NEAR(got / want, 1.0, tol) << what << ": got " << got << ", want " << want;
}
}  // namespace

TEST(SphereUnion, OneSphere) {
  const UnionProperties p = union_properties({{{0.3, -0.2, 0.1}, 0.7}});
  const double v = 4.0 / 3 * pi * std::pow(0.7, 3);
  expect_rel(p.volume, v, 1e-10, "volume");
  expect_rel(p.area, 4 * pi * 0.49, 1e-10, "area");
  EXPECT_NEAR((p.centroid - Eigen::Vector3d(0.3, -0.2, 0.1)).norm(), 0, 1e-12);
  for (int k = 0; k < 3; ++k) expect_rel(p.inertia(k, k), 0.4 * v * 0.49, 1e-10, "inertia");
  EXPECT_NEAR(p.inertia(0, 1), 0, 1e-14);
  EXPECT_LT(p.relative_error, 1e-4);
}

TEST(SphereUnion, TwoSphereLensVolume) {
  // Lens of two spheres R1, R2 at distance d: pi (R1+R2-d)^2 (d^2 + 2d(R1+R2) - 3(R1-R2)^2) / (12 d).
  const double r1 = 0.5, r2 = 0.35, d = 0.6;
  const double lens = pi * std::pow(r1 + r2 - d, 2) * (d * d + 2 * d * (r1 + r2) - 3 * std::pow(r1 - r2, 2)) / (12 * d);
  const double v = 4.0 / 3 * pi * (std::pow(r1, 3) + std::pow(r2, 3)) - lens;
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
  const UnionProperties p = union_properties({{{0, 0, 0}, r1}, {d * axis, r2}});
  expect_rel(p.volume, v, 1e-7, "union volume");
  EXPECT_LT(p.relative_error, 1e-4);
}

TEST(SphereUnion, ReferenceThreeSphereBody) {
  // shared clump-metrics.md: r = 0.5 at x = 0, 0.6, 1.2: V 1.352979, COM x 0.6,
  // I_xx 0.144949, I_yy = I_zz 0.506860 (sum of spheres: 1.570796, 0.157080, 0.534071).
  const std::vector<Sphere> s{{{0, 0, 0}, 0.5}, {{0.6, 0, 0}, 0.5}, {{1.2, 0, 0}, 0.5}};
  const UnionProperties p = union_properties(s);
  expect_rel(p.volume, 1.352979, 1e-6, "V");
  EXPECT_NEAR(p.centroid.x(), 0.6, 1e-9);
  expect_rel(p.inertia(0, 0), 0.144949, 1e-5, "Ixx");
  expect_rel(p.inertia(1, 1), 0.506860, 1e-5, "Iyy");
  expect_rel(p.inertia(2, 2), 0.506860, 1e-5, "Izz");
  EXPECT_LT(p.relative_error, 1e-4);
  const UnionProperties sum = sum_of_spheres_properties(s);
  expect_rel(sum.volume, 1.570796, 1e-6, "sum V");
  expect_rel(sum.inertia(0, 0), 0.157080, 1e-5, "sum Ixx");
  expect_rel(sum.inertia(1, 1), 0.534071, 1e-5, "sum Iyy");
}

TEST(SphereUnion, RotatedAsymmetricChainMatchesAxisymmetricReference) {
  const std::vector<std::pair<double, double>> xr{{0, 0.5}, {0.45, 0.3}, {0.8, 0.42}, {1.3, 0.25}, {0.1, 0.2}};
  const AxisymmetricRef ref = axisymmetric(xr);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.9, Eigen::Vector3d(0.3, 1, -0.4).normalized()).toRotationMatrix();
  const Eigen::Vector3d shift(2, -1, 0.5);
  std::vector<Sphere> s;
  for (auto [x, r] : xr) s.push_back({R * Eigen::Vector3d(x, 0, 0) + shift, r});
  const UnionProperties p = union_properties(s);
  expect_rel(p.volume, ref.v, 1e-6, "V");
  EXPECT_NEAR((p.centroid - (R * Eigen::Vector3d(ref.xc, 0, 0) + shift)).norm(), 0, 1e-7);
  const Eigen::Matrix3d body = R.transpose() * p.inertia * R;  // back to the chain's own axes
  expect_rel(body(0, 0), ref.i_axis, 1e-5, "I_axis");
  expect_rel(body(1, 1), ref.i_perp, 1e-5, "I_perp");
  expect_rel(body(2, 2), ref.i_perp, 1e-5, "I_perp");
  EXPECT_NEAR(body(0, 1) / ref.i_perp, 0, 1e-6);
  EXPECT_LT(p.relative_error, 1e-4);
}

TEST(SphereUnion, DenseRandomClusterAgreesWithChordIntegration) {
  // 30 random spheres: the slice method against an independent exact-chord line integral on
  // a fine 2-D grid (its own error ~1e-4 at this resolution).
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1), ur(0.2, 0.6);
  std::vector<Sphere> s;
  for (int i = 0; i < 30; ++i) s.push_back({{u(rng), 0.6 * u(rng), 0.4 * u(rng)}, ur(rng)});
  const UnionProperties p = union_properties(s);
  const int n = 1200;
  const double lo = -1.7, hi = 1.7, h = (hi - lo) / n;
  double v = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (auto [a, b] : union_chords(s, lo + (i + 0.5) * h, lo + (j + 0.5) * h)) v += (b - a) * h * h;
  expect_rel(p.volume, v, 3e-4, "V");
  EXPECT_LT(p.relative_error, 1e-4);
  EXPECT_LT(p.volume, sum_of_spheres_properties(s).volume);
}

TEST(SphereUnion, IdenticalAndNestedSpheresCountOnce) {
  const double v = 4.0 / 3 * pi;
  expect_rel(union_properties({{{0, 0, 0}, 1}, {{0, 0, 0}, 1}}).volume, v, 1e-10, "identical");
  expect_rel(union_properties({{{0, 0, 0}, 1}, {{0.2, 0.1, 0}, 0.5}}).volume, v, 1e-10, "nested");
}

TEST(SphereUnion, RejectsBadSpheres) {
  EXPECT_THROW(union_properties({}), Error);
  EXPECT_THROW(union_properties({{{0, 0, 0}, -1}}), Error);
  EXPECT_THROW(union_properties({{{0, NAN, 0}, 1}}), Error);
}

// A chain of 900 equal spheres along z, each overlapping the next: large enough to be shared
// out over the threads and to report progress. V = N V_s - (N - 1) V_lens, with the lens of two
// spheres of radius r at distance d: pi (4r + d)(2r - d)^2 / 12. The same bits on one and on two
// threads (each interval's moments are summed in order).
TEST(SphereUnion, LargeUnionIsThreadIndependentReportsProgressAndMatchesTheLensFormula) {
  const int n = 900;
  const double r = 1.0, d = 1.5;
  std::vector<Sphere> chain;
  for (int i = 0; i < n; ++i) chain.push_back({Eigen::Vector3d(0, 0, d * i), r});
  double last_fraction = 0;
  int reports = 0;
  UnionProperties one, two;
  {
    const ProgressScope progress([&](std::string_view task, double fraction) {
      EXPECT_EQ(task, "union of 900 spheres");
      EXPECT_GE(fraction, last_fraction);
      last_fraction = fraction;
      ++reports;
    });
    omp_set_num_threads(1);
    one = union_properties(chain);
    EXPECT_EQ(last_fraction, 1.0);
    EXPECT_GT(reports, 10);
    omp_set_num_threads(2);
    last_fraction = 0;
    two = union_properties(chain);
  }
  EXPECT_EQ(one.volume, two.volume);
  EXPECT_EQ(one.centroid, two.centroid);
  EXPECT_EQ(one.inertia, two.inertia);
  const double pi = std::numbers::pi;
  const double lens = pi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12;
  EXPECT_NEAR(one.volume, n * 4.0 / 3 * pi * r * r * r - (n - 1) * lens, 1e-9 * one.volume);
}
