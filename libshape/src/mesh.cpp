#include "clumpkit/shape/mesh.hpp"

#include <limits>
#include <utility>

namespace clumpkit::shape {

Bounds bounds(const Mesh& mesh) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Bounds b{Eigen::Vector3d::Constant(inf), Eigen::Vector3d::Constant(-inf)};
  for (const auto& v : mesh.vertices) {
    b.lo = b.lo.cwiseMin(v);
    b.hi = b.hi.cwiseMax(v);
  }
  return b;
}

Mesh transformed(const Mesh& mesh, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Mesh out = mesh;
  for (auto& v : out.vertices) v = R * v + t;
  if (R.determinant() < 0) flip_orientation(out);
  return out;
}

void flip_orientation(Mesh& mesh) {
  for (auto& f : mesh.faces) std::swap(f[1], f[2]);
}

}  // namespace clumpkit::shape
