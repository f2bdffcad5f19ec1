#pragma once
// CGAL types and conversions, private to libshape/src.
#include "clumpkit/shape/mesh.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <array>
#include <vector>

namespace clumpkit::shape::cgal {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;

struct Soup {
  std::vector<Point> points;
  std::vector<std::array<std::size_t, 3>> triangles;
};

Soup to_soup(const Mesh& mesh);
Mesh from_surface_mesh(const SurfaceMesh& sm);
// Orients the soup (duplicating non-manifold vertices) and builds a surface mesh.
SurfaceMesh to_surface_mesh(Soup soup);

}  // namespace clumpkit::shape::cgal
