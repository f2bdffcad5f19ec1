#pragma once
// A triangle mesh in SI units (metres): shared vertices and index triples.
#include <Eigen/Dense>

#include <array>
#include <vector>

namespace clumpkit::shape {

struct Mesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> faces;  // counter-clockwise seen from outside

  Eigen::Vector3d corner(std::size_t face, int k) const { return vertices[faces[face][k]]; }
};

// Axis-aligned bounds of the vertices.
struct Bounds {
  Eigen::Vector3d lo, hi;
  Eigen::Vector3d size() const { return hi - lo; }
  double diagonal() const { return size().norm(); }
};
Bounds bounds(const Mesh& mesh);

// x' = R x + t applied to every vertex.
Mesh transformed(const Mesh& mesh, const Eigen::Matrix3d& R, const Eigen::Vector3d& t);
// Every face with its winding reversed (normals flipped).
void flip_orientation(Mesh& mesh);

}  // namespace clumpkit::shape
