#pragma once
// Triangle-mesh walls (an STL hopper, a box, a plate) with prescribed motion, and the
// sphere-mesh contact search: one contact per touched face, edge or vertex, so a sphere
// touching an edge or a vertex shared by several triangles gets one contact, not several;
// edges and vertices in the tangent plane of an accepted contact (coplanar neighbours) add none.
#include <Eigen/Dense>

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace clumpkit::dem {

// Prescribed motion: a constant translation velocity and rotation rate about an axis active for
// t in [start, end), plus (added to them) a piecewise-linear translation velocity profile
// (zero outside its times) and a piecewise-linear angle profile about the same axis (held at
// its end values outside its times).
struct WallMotion {
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // m/s
  Eigen::Vector3d axis_point = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();          // unit
  double angular_velocity = 0;                               // rad/s about axis
  double start = 0, end = 1e300;                             // s
  std::vector<std::pair<double, Eigen::Vector3d>> velocity_profile;  // (t, v), t ascending
  std::vector<std::pair<double, double>> angle_profile;              // (t, theta), t ascending

  double active_time(double t) const { return std::clamp(t, start, end) - start; }
  bool moving(double t) const { return t >= start && t < end; }
  Eigen::Vector3d displacement(double t) const;   // of the axis point since t = 0
  Eigen::Vector3d translation_velocity(double t) const;
  double angle(double t) const;                   // about the axis since t = 0
  double angular_rate(double t) const;
};

struct MeshWall {
  std::vector<Eigen::Vector3d> rest;                 // vertices at t = 0, m
  std::vector<Eigen::Vector3d> vertices;             // vertices now
  std::vector<std::array<int, 3>> triangles;
  int material = 0;
  WallMotion motion;
};

// A wall from a triangle mesh (libshape), vertices placed at t = 0.
MeshWall make_mesh_wall(const std::vector<Eigen::Vector3d>& vertices, const std::vector<std::array<int, 3>>& triangles,
                        int material, const WallMotion& motion = {});

// Places the wall's vertices at time t (rotation about the moving axis, then translation).
void move_wall(MeshWall& wall, double t);
// Velocity of the wall's material point q at time t.
Eigen::Vector3d wall_velocity(const MeshWall& wall, const Eigen::Vector3d& q, double t);

enum class Feature { face, edge, vertex };

struct MeshContact {
  Eigen::Vector3d point;   // closest point on the mesh
  double distance = 0;     // from the sphere centre
  Feature feature = Feature::face;
  std::uint64_t feature_id = 0;  // triangle, edge (a, b) or vertex index: stable for the history
};

// Contacts of a sphere (centre c, radius r) with the wall after the feature rules above.
std::vector<MeshContact> mesh_contacts(const MeshWall& wall, const Eigen::Vector3d& c, double r);
// The same over the candidate triangles only (a neighbour list's cull); every triangle the
// sphere touches must be among them.
std::vector<MeshContact> mesh_contacts(const MeshWall& wall, const Eigen::Vector3d& c, double r,
                                       std::span<const int> candidates);

}  // namespace clumpkit::dem
