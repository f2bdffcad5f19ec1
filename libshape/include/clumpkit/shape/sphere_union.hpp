#pragma once
// Mass properties of a union of spheres, overlaps counted once, with an error estimate.
//
// Method: slice along z. Each slice is a union of disks whose area moments (up to second
// order) are exact, by Green's theorem on the exposed circular arcs. The z-integral is split
// at every event where the slice topology changes (sphere poles, the z-extent of every
// pairwise intersection circle); each half interval is mapped by z = z_end ± L u² (which
// removes the square-root behaviour at an event) and integrated by Gauss-Legendre in u. The
// error estimate is the difference between the 5- and 6-point rules (both exact for a lone sphere) (the 6-point result is
// returned).
#include <Eigen/Dense>

#include <vector>

namespace clumpkit::shape {

struct Sphere {
  Eigen::Vector3d centre;
  double radius = 0;
};

struct UnionProperties {
  double volume = 0;             // m^3
  double area = 0;               // m^2, the union's outer surface
  Eigen::Vector3d centroid;      // m
  Eigen::Matrix3d inertia;       // kg m^2 at unit density, about the centroid
  double relative_error = 0;     // estimated bound on the relative error of volume and inertia
};

UnionProperties union_properties(const std::vector<Sphere>& spheres);

// What an engine computes when it sums the spheres (parallel-axis theorem, overlaps counted
// every time): V = sum 4/3 pi r^3, I = sum (2/5 m r^2 1 + m (|d|^2 1 - d d^T)).
UnionProperties sum_of_spheres_properties(const std::vector<Sphere>& spheres);

// Intervals of the line {(x, y, z) : x real} inside the union, sorted and merged.
std::vector<std::pair<double, double>> union_chords(const std::vector<Sphere>& spheres, double y, double z);

}  // namespace clumpkit::shape
