#include "clumpkit/shape/clump.hpp"

#include "clumpkit/shape/principal_frame.hpp"

#include <algorithm>
#include <cmath>

namespace clumpkit::shape {

double Clump::min_radius() const {
  double r = spheres.empty() ? 0 : spheres[0].radius;
  for (const auto& s : spheres) r = std::min(r, s.radius);
  return r;
}

double Clump::max_radius() const {
  double r = 0;
  for (const auto& s : spheres) r = std::max(r, s.radius);
  return r;
}

Clump canonical_clump(const std::vector<Sphere>& mesh_spheres) {
  const UnionProperties u = union_properties(mesh_spheres);
  const PrincipalFrame frame = principal_frame(u.inertia);
  Clump c;
  c.rotation = frame.axes.transpose();
  c.translation = -c.rotation * u.centroid;
  // Spheres already in their canonical frame (within the integration error) stay exactly where
  // they are, so that export followed by import gives back the same numbers.
  const double size = std::cbrt(u.volume);
  if (u.centroid.norm() <= 1e-6 * size && (frame.axes - Eigen::Matrix3d::Identity()).norm() <= 1e-6) {
    c.rotation.setIdentity();
    c.translation.setZero();
  }
  for (const auto& s : mesh_spheres) c.spheres.push_back({c.rotation * s.centre + c.translation, s.radius});
  c.union_unit = u;
  c.union_unit.centroid.setZero();
  c.union_unit.inertia = frame.moments.asDiagonal();
  c.principal_moments = frame.moments;
  c.sum_unit = sum_of_spheres_properties(c.spheres);
  return c;
}

std::vector<Sphere> mesh_frame_spheres(const Clump& clump) {
  std::vector<Sphere> out;
  for (const auto& s : clump.spheres) out.push_back({clump.rotation.transpose() * (s.centre - clump.translation), s.radius});
  return out;
}

}  // namespace clumpkit::shape
