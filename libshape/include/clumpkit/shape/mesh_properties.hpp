#pragma once
// Exact mass properties of a closed triangle mesh (divergence theorem over signed tetrahedra).
#include "clumpkit/shape/mesh.hpp"
#include "clumpkit/shape/principal_frame.hpp"

#include <Eigen/Dense>

namespace clumpkit::shape {

// Principal dimensions: extents along the principal axes, sorted L >= W >= T.
struct Dimensions {
  double length = 0, width = 0, thickness = 0;
};

struct MeshProperties {
  double volume = 0;               // m^3 (negative for an inward-oriented mesh)
  double area = 0;                 // m^2
  Eigen::Vector3d centroid;        // m
  Eigen::Matrix3d inertia;         // kg m^2 at unit density, about the centroid
  PrincipalFrame principal;        // of `inertia`
  Dimensions dimensions;           // m
  double equivalent_diameter = 0;  // diameter of the sphere of equal volume, (6V/pi)^(1/3)
  double sphericity = 0;           // pi^(1/3) (6V)^(2/3) / A
};

double signed_volume(const Mesh& mesh);
double surface_area(const Mesh& mesh);
MeshProperties mesh_properties(const Mesh& mesh);

// Extents of the points along the columns of `axes`, sorted descending.
Dimensions principal_dimensions(const std::vector<Eigen::Vector3d>& points, const Eigen::Matrix3d& axes);

}  // namespace clumpkit::shape
