#pragma once
// Placing bodies in a box region with no initial overlap and random orientation, from a
// template (a clump or a sphere) scaled per body from a normal size distribution.
#include "clumpkit/dem/engine/world.hpp"
#include "clumpkit/shape/clump.hpp"

#include <cstdint>
#include <vector>

namespace clumpkit::dem {

// A body in its principal frame: sphere offsets from the COM, mass, principal moments.
struct BodyTemplate {
  std::vector<std::pair<Eigen::Vector3d, double>> spheres;
  double mass = 0;
  Eigen::Vector3d inertia = Eigen::Vector3d::Zero();
  double bounding_radius() const;  // largest |offset| + r
  BodyTemplate scaled(double s) const;  // lengths x s, mass x s^3, inertia x s^5
};

// The template of a clump (libshape, canonical frame): its spheres, exact union mass and moments.
BodyTemplate body_template(const shape::Clump& c);

struct Insertion {
  Eigen::Vector3d lo, hi;       // box region the whole body must fit in
  int count = 0;
  double size_sd = 0;           // standard deviation of the scale factor (mean 1), clipped to +-3 sd
  std::vector<double> size_classes;  // if given: each body's scale is one of these, equally likely (size_sd unused)
  bool random_orientation = true;
  std::uint64_t seed = 1;
  int material = 0;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  int max_attempts_per_body = 1000;
};

struct InsertionResult {
  int inserted = 0;
  std::vector<double> scales;
};

// Bodies are placed by random trials rejecting any overlap of one of their spheres with a sphere
// already in the world (found on a grid, so placing N bodies costs O(N) trials, not O(N^2));
// stops early (inserted < count) when the region is full.
InsertionResult insert_bodies(World& w, const BodyTemplate& t, const Insertion& how);

}  // namespace clumpkit::dem
