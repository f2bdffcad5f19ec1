#include "clumpkit/shape/mesh_properties.hpp"
#include "clumpkit/shape/seed_shapes.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

using namespace clumpkit;
using namespace clumpkit::shape;

TEST(MeshProperties, BoxIsExact) {
  const double a = 3, b = 2, c = 1, V = a * b * c;
  const MeshProperties p = mesh_properties(test::box(a, b, c));
  EXPECT_NEAR(p.volume, V, 1e-12);
  EXPECT_NEAR(p.area, 2 * (a * b + b * c + a * c), 1e-12);
  EXPECT_NEAR((p.centroid - Eigen::Vector3d(a / 2, b / 2, c / 2)).norm(), 0, 1e-12);
  // I_xx = V (b^2 + c^2) / 12 and cyclic; products vanish.
  EXPECT_NEAR(p.inertia(0, 0), V * (b * b + c * c) / 12, 1e-12);
  EXPECT_NEAR(p.inertia(1, 1), V * (a * a + c * c) / 12, 1e-12);
  EXPECT_NEAR(p.inertia(2, 2), V * (a * a + b * b) / 12, 1e-12);
  EXPECT_NEAR(p.inertia(0, 1), 0, 1e-12);
  EXPECT_NEAR(p.dimensions.length, a, 1e-12);
  EXPECT_NEAR(p.dimensions.width, b, 1e-12);
  EXPECT_NEAR(p.dimensions.thickness, c, 1e-12);
  EXPECT_NEAR(p.equivalent_diameter, std::cbrt(6 * V / std::numbers::pi), 1e-12);
}

TEST(MeshProperties, TetrahedronIsExact) {
  // Corners 0, e1, e2, e3: V = 1/6, centroid 1/4; about the centroid
  // I_xx = 1/80 and I_xy = +1/480 (int x^2 = V/10, int xy = V/20 about the origin).
  const MeshProperties p = mesh_properties(test::unit_tetrahedron());
  EXPECT_NEAR(p.volume, 1.0 / 6, 1e-15);
  EXPECT_NEAR((p.centroid - Eigen::Vector3d::Constant(0.25)).norm(), 0, 1e-15);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(p.inertia(i, i), 1.0 / 80, 1e-15);
    EXPECT_NEAR(p.inertia(i, (i + 1) % 3), 1.0 / 480, 1e-15);
  }
  // Eigenvalues: 1/96 (twice) and 1/60 along (1,1,1).
  EXPECT_NEAR(p.principal.moments[0], 1.0 / 96, 1e-15);
  EXPECT_NEAR(p.principal.moments[1], 1.0 / 96, 1e-15);
  EXPECT_NEAR(p.principal.moments[2], 1.0 / 60, 1e-15);
  EXPECT_NEAR(std::abs(p.principal.axes.col(2).dot(Eigen::Vector3d::Ones().normalized())), 1.0, 1e-12);
}

TEST(MeshProperties, ScalesAndTranslatesCorrectly) {
  const Mesh m = transformed(test::unit_tetrahedron(), 2.0 * Eigen::Matrix3d::Identity(), Eigen::Vector3d(5, -1, 2));
  const MeshProperties p = mesh_properties(m);
  EXPECT_NEAR(p.volume, 8.0 / 6, 1e-12);
  EXPECT_NEAR(p.inertia(0, 0), 32.0 / 80, 1e-12);  // scales as s^5
  EXPECT_NEAR((p.centroid - Eigen::Vector3d(5.5, -0.5, 2.5)).norm(), 0, 1e-12);
}

TEST(MeshProperties, RotatedBoxPrincipalAxes) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Mesh m = transformed(test::box(3, 2, 1), R, Eigen::Vector3d(0.1, 0.2, 0.3));
  const MeshProperties p = mesh_properties(m);
  EXPECT_NEAR(p.principal.moments[0], 6 * 5 / 12.0, 1e-10);
  EXPECT_NEAR(p.principal.moments[1], 6 * 10 / 12.0, 1e-10);
  EXPECT_NEAR(p.principal.moments[2], 6 * 13 / 12.0, 1e-10);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::abs(p.principal.axes.col(k).dot(R.col(k))), 1.0, 1e-10);
  EXPECT_NEAR(p.principal.axes.determinant(), 1.0, 1e-12);
  EXPECT_NEAR(p.dimensions.length, 3, 1e-10);
  EXPECT_NEAR(p.dimensions.width, 2, 1e-10);
  EXPECT_NEAR(p.dimensions.thickness, 1, 1e-10);
}

namespace {
// Relative errors of a tessellated ellipsoid (semi-axes A, B, C) against
// V = 4/3 pi A B C and I_xx = V (B^2 + C^2)/5 (and cyclic).
std::array<double, 4> ellipsoid_errors(double A, double B, double C, int rings, int segments) {
  SeedShape s;
  s.length = 2 * A, s.width = 2 * B, s.thickness = 2 * C;
  const MeshProperties p = mesh_properties(make_seed(s, {rings, segments}));
  const double V = 4.0 / 3 * std::numbers::pi * A * B * C;
  return {std::abs(p.volume / V - 1), std::abs(p.inertia(0, 0) / (V * (B * B + C * C) / 5) - 1),
          std::abs(p.inertia(1, 1) / (V * (A * A + C * C) / 5) - 1),
          std::abs(p.inertia(2, 2) / (V * (A * A + B * B) / 5) - 1)};
}
}  // namespace

TEST(MeshProperties, TessellatedSphereConvergesToAnalytic) {
  const auto coarse = ellipsoid_errors(1, 1, 1, 16, 16);
  const auto fine = ellipsoid_errors(1, 1, 1, 256, 256);
  for (int k = 0; k < 4; ++k) {
    EXPECT_LT(fine[k], coarse[k] / 50) << k;
    EXPECT_LT(fine[k], 3e-4) << k;
  }
}

TEST(MeshProperties, TessellatedEllipsoidConvergesToAnalytic) {
  const auto coarse = ellipsoid_errors(3, 2, 1, 16, 16);
  const auto fine = ellipsoid_errors(3, 2, 1, 256, 256);
  for (int k = 0; k < 4; ++k) {
    EXPECT_LT(fine[k], coarse[k] / 50) << k;
    EXPECT_LT(fine[k], 3e-4) << k;
  }
}
