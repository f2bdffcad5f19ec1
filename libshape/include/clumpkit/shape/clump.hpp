#pragma once
// A multi-sphere clump in its canonical body frame, with the union's mass properties.
//
// Body frame: origin at the centre of mass of the sphere union, axes along its principal
// axes with I1 <= I2 <= I3, right-handed (see principal_frame for the fixed sign choices).
// x_body = rotation * x_mesh + translation.
#include "clumpkit/shape/sphere_union.hpp"

#include <Eigen/Dense>

#include <string>
#include <vector>

namespace clumpkit::shape {

struct Clump {
  std::vector<Sphere> spheres;            // body frame, m
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // body_from_mesh
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  UnionProperties union_unit;             // of the union, unit density, body frame
  UnionProperties sum_unit;               // sum of spheres, unit density, body frame
  Eigen::Vector3d principal_moments;      // of union_unit.inertia, ascending (m^5)
  double density = 1000;                  // kg/m^3 applied to the union volume
  double mass() const { return density * union_unit.volume; }
  Eigen::Matrix3d inertia() const { return density * union_unit.inertia; }  // kg m^2
  double min_radius() const;
  double max_radius() const;
};

// What a clump may be: 1 to max_clump_spheres spheres, finite, each radius at least
// min_radius_ratio of the largest, no sphere further than max_extent_ratio largest radii from
// the first, the largest radius within sphere_radius_bound, no sphere listed twice. Throws
// clumpkit::Error naming the sphere and the bound.
inline constexpr std::size_t max_clump_spheres = 1000;
inline constexpr double min_radius_ratio = 1e-3;
inline constexpr double max_extent_ratio = 1000;
void check_clump_spheres(const std::vector<Sphere>& spheres);

// Connected groups of the spheres, two spheres joined when they overlap or touch
// (|c_i - c_j| <= r_i + r_j): 1 for a clump that is one rigid piece.
int sphere_groups(const std::vector<Sphere>& spheres);

// What a user should know about a valid layout: spheres in separate groups (one rigid body across
// gaps) and spheres wholly inside a larger one (no shape, but contacts computed). Empty if neither.
std::vector<std::string> sphere_layout_notes(const std::vector<Sphere>& spheres);

// Builds the canonical clump from spheres given in the mesh frame (density left at default);
// checks them first (check_clump_spheres).
Clump canonical_clump(const std::vector<Sphere>& mesh_frame_spheres);
// The spheres laid back in the mesh frame: x_mesh = R^T (x_body - t).
std::vector<Sphere> mesh_frame_spheres(const Clump& clump);

}  // namespace clumpkit::shape
