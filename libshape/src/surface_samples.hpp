#pragma once
// Area-weighted random points on a mesh surface (private to libshape/src).
#include "clumpkit/shape/mesh.hpp"
#include "random.hpp"

#include <vector>

namespace clumpkit::shape {

// `count` points: a face chosen with probability proportional to its area, then a uniform
// point in it (reflected barycentric pair).
std::vector<Eigen::Vector3d> surface_samples(const Mesh& mesh, int count, Random& rng);

}  // namespace clumpkit::shape
