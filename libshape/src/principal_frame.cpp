#include "clumpkit/shape/principal_frame.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>

namespace clumpkit::shape {
namespace {

// Makes the largest-magnitude component of v positive.
Eigen::Vector3d sign_fixed(Eigen::Vector3d v) {
  Eigen::Index k;
  v.cwiseAbs().maxCoeff(&k);
  return v[k] < 0 ? Eigen::Vector3d(-v) : v;
}

// In the plane spanned by u and w, the unit projection of the coordinate axis closest to it.
Eigen::Vector3d axis_in_plane(const Eigen::Vector3d& u, const Eigen::Vector3d& w) {
  Eigen::Vector3d best = u;
  double best_norm = -1.0;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(k);
    const Eigen::Vector3d p = u.dot(e) * u + w.dot(e) * w;
    if (p.norm() > best_norm + 1e-12) {
      best_norm = p.norm();
      best = p;
    }
  }
  return best.normalized();
}

}  // namespace

PrincipalFrame principal_frame(const Eigen::Matrix3d& inertia, double relative_tolerance) {
  const Eigen::Matrix3d sym = 0.5 * (inertia + inertia.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(sym);
  PrincipalFrame frame;
  frame.moments = solver.eigenvalues();
  Eigen::Matrix3d a = solver.eigenvectors();
  const double scale = std::max(std::abs(frame.moments[2]), 1e-300);
  const bool same01 = std::abs(frame.moments[1] - frame.moments[0]) <= relative_tolerance * scale;
  const bool same12 = std::abs(frame.moments[2] - frame.moments[1]) <= relative_tolerance * scale;
  if (same01 && same12) {
    a.setIdentity();
  } else if (same01) {
    a.col(0) = axis_in_plane(a.col(0), a.col(1));
    a.col(1) = a.col(2).cross(a.col(0)).normalized();
  } else if (same12) {
    a.col(1) = axis_in_plane(a.col(1), a.col(2));
  }
  a.col(0) = sign_fixed(a.col(0));
  a.col(1) = sign_fixed(a.col(1));
  a.col(2) = a.col(0).cross(a.col(1)).normalized();
  frame.axes = a;
  return frame;
}

}  // namespace clumpkit::shape
