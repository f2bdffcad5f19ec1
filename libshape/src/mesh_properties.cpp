#include "clumpkit/shape/mesh_properties.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace clumpkit::shape {

double signed_volume(const Mesh& mesh) {
  double six_v = 0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    six_v += mesh.corner(f, 0).dot(mesh.corner(f, 1).cross(mesh.corner(f, 2)));
  return six_v / 6.0;
}

double surface_area(const Mesh& mesh) {
  double a = 0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    a += 0.5 * (mesh.corner(f, 1) - mesh.corner(f, 0)).cross(mesh.corner(f, 2) - mesh.corner(f, 0)).norm();
  return a;
}

Dimensions principal_dimensions(const std::vector<Eigen::Vector3d>& points, const Eigen::Matrix3d& axes) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& p : points) {
    const Eigen::Vector3d q = axes.transpose() * p;
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  std::array<double, 3> e{hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
  std::sort(e.begin(), e.end(), std::greater<>());
  return {e[0], e[1], e[2]};
}

MeshProperties mesh_properties(const Mesh& mesh) {
  // Each face with a reference point o spans a tetrahedron of signed volume
  // V = a.(b x c)/6 (a, b, c relative to o); its second moment about o is
  // V/20 (a a^T + b b^T + c c^T + s s^T), s = a + b + c (Tonon 2004).
  Eigen::Vector3d o = Eigen::Vector3d::Zero();
  for (const auto& v : mesh.vertices) o += v;
  if (!mesh.vertices.empty()) o /= static_cast<double>(mesh.vertices.size());

  double volume = 0, area = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Eigen::Vector3d a = mesh.corner(f, 0) - o, b = mesh.corner(f, 1) - o, c = mesh.corner(f, 2) - o;
    const double v = a.dot(b.cross(c)) / 6.0;
    const Eigen::Vector3d s = a + b + c;
    volume += v;
    first += v * s / 4.0;
    second += v / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
    area += 0.5 * (b - a).cross(c - a).norm();
  }

  MeshProperties p;
  p.volume = volume;
  p.area = area;
  const Eigen::Vector3d rel = volume != 0 ? Eigen::Vector3d(first / volume) : Eigen::Vector3d::Zero();
  p.centroid = o + rel;
  const Eigen::Matrix3d central = second - volume * rel * rel.transpose();  // parallel-axis shift
  p.inertia = central.trace() * Eigen::Matrix3d::Identity() - central;      // I = tr(C) 1 - C
  p.principal = principal_frame(p.inertia);
  std::vector<Eigen::Vector3d> centred;
  centred.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) centred.push_back(v - p.centroid);
  p.dimensions = principal_dimensions(centred, p.principal.axes);
  const double v_abs = std::abs(volume);
  p.equivalent_diameter = std::cbrt(6.0 * v_abs / std::numbers::pi);
  p.sphericity = area > 0 ? std::cbrt(std::numbers::pi) * std::pow(6.0 * v_abs, 2.0 / 3.0) / area : 0.0;
  return p;
}

}  // namespace clumpkit::shape
