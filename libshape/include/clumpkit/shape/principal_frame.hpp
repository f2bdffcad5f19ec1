#pragma once
// Principal moments and axes of an inertia tensor, in a deterministic right-handed frame.
#include <Eigen/Dense>

namespace clumpkit::shape {

struct PrincipalFrame {
  Eigen::Vector3d moments;  // ascending: I1 <= I2 <= I3
  Eigen::Matrix3d axes;     // columns are the axes of I1, I2, I3; det = +1
};

// Eigen-decomposition with fixed choices: each of the first two axes has its largest
// component positive, the third is their cross product; where moments coincide within
// `relative_tolerance`, the axes in the degenerate plane are the projections of the
// coordinate axes (so a sphere's frame is the identity).
PrincipalFrame principal_frame(const Eigen::Matrix3d& inertia, double relative_tolerance = 1e-9);

}  // namespace clumpkit::shape
