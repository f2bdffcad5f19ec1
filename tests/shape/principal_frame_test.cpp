#include "clumpkit/shape/principal_frame.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

using namespace clumpkit::shape;

TEST(PrincipalFrame, AscendingRightHandedAndDeterministic) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Eigen::Vector3d(-1, 0.5, 2).normalized()).toRotationMatrix();
  const Eigen::Matrix3d I = R * Eigen::Vector3d(3, 1, 2).asDiagonal() * R.transpose();
  const PrincipalFrame f = principal_frame(I);
  EXPECT_NEAR(f.moments[0], 1, 1e-12);
  EXPECT_NEAR(f.moments[1], 2, 1e-12);
  EXPECT_NEAR(f.moments[2], 3, 1e-12);
  EXPECT_NEAR(f.axes.determinant(), 1, 1e-12);
  EXPECT_NEAR((f.axes.transpose() * I * f.axes - Eigen::Matrix3d(f.moments.asDiagonal())).norm(), 0, 1e-12);
  // Largest component of the first two axes is positive.
  for (int c = 0; c < 2; ++c) {
    Eigen::Index k;
    f.axes.col(c).cwiseAbs().maxCoeff(&k);
    EXPECT_GT(f.axes(k, c), 0);
  }
  const PrincipalFrame g = principal_frame(-(-I));
  EXPECT_EQ((f.axes - g.axes).norm(), 0.0);
}

TEST(PrincipalFrame, SphereGivesIdentity) {
  const PrincipalFrame f = principal_frame(2.5 * Eigen::Matrix3d::Identity());
  EXPECT_EQ((f.axes - Eigen::Matrix3d::Identity()).norm(), 0.0);
}

TEST(PrincipalFrame, DegeneratePairAlignsWithCoordinateAxes) {
  // Body of revolution about z: I1 = I2 < I3; the in-plane axes are x and y.
  const PrincipalFrame f = principal_frame(Eigen::Vector3d(1, 1, 3).asDiagonal());
  EXPECT_NEAR((f.axes - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
}
