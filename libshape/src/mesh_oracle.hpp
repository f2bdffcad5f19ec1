#pragma once
// Geometric queries on a closed triangle mesh (CGAL AABB tree), private to libshape/src:
// signed distance, inside test, and the exact inside intervals of an axis-parallel line.
#include "clumpkit/shape/mesh.hpp"
#include "clumpkit/shape/sphere_union.hpp"

#include <memory>
#include <utility>
#include <vector>

namespace clumpkit::shape {

class MeshOracle {
public:
  explicit MeshOracle(const Mesh& mesh);  // mesh: a closed solid
  ~MeshOracle();
  MeshOracle(const MeshOracle&) = delete;
  MeshOracle& operator=(const MeshOracle&) = delete;

  // Distance to the surface, positive inside; `gradient` (unit) points towards increasing value.
  double signed_distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient = nullptr) const;
  bool inside(const Eigen::Vector3d& p) const;
  // Sorted, disjoint x-intervals where the line {(x, y, z)} is inside the mesh.
  std::vector<std::pair<double, double>> inside_intervals_x(double y, double z) const;
  const Bounds& box() const { return box_; }

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Bounds box_;
};

// How far the worst sphere sticks out of the mesh: max_i (r_i - signed distance of c_i), m
// (<= 0 when every sphere is inside).
double max_protrusion(const MeshOracle& oracle, const std::vector<Sphere>& spheres);

// Length of the intersection of two sorted, disjoint interval lists.
double overlap_length(const std::vector<std::pair<double, double>>& a, const std::vector<std::pair<double, double>>& b);
double total_length(const std::vector<std::pair<double, double>>& a);

}  // namespace clumpkit::shape
