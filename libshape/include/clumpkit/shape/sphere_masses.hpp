#pragma once
// Per-sphere masses for the engines that sum a clump's spheres (LAMMPS' fix gravity and
// rigid/small, Yade's clump properties): masses that add up to the exact union mass, whose
// barycentre is the union's centre of mass (so gravity puts no torque on a clump in free fall),
// whose products of inertia vanish in the body frame (so the engine's principal axes are ours)
// and, when the spheres allow it, whose summed inertia (each sphere a solid ball, 2/5 m r^2
// about its centre plus the parallel-axis term) is the union's inertia tensor.
//
// Method: the masses closest to the volume-proportional ones, min sum (m_i - w_i)^2 / w_i,
// subject to the linear moment conditions A m = b, by the weighted minimum-norm solution
// m = w + W^(1/2) pinv(A W^(1/2)) (b - A w); when a mass would fall below its floor (1e-3 of its
// volume weight), NLopt's SLSQP finds which masses the bounds hold and the same step solves the
// rest exactly. The richest set of conditions that can be met with positive masses
// is kept and reported.
#include "clumpkit/shape/sphere_union.hpp"

#include <Eigen/Dense>

#include <string>
#include <vector>

namespace clumpkit::shape {

// What the masses reproduce; each level includes the ones before it.
enum class MassMatch {
  mass,     // the sum only (volume-proportional masses)
  centre,   // + the barycentre is the union COM
  axes,     // + no products of inertia in the body frame: the principal axes are the union's
  inertia,  // + the summed inertia tensor is the union's
};

std::string to_string(MassMatch match);

struct SphereMasses {
  std::vector<double> mass;  // kg, one per sphere
  MassMatch match = MassMatch::mass;
};

// spheres in the body frame (COM at the origin); inertia about the COM in the same frame, kg m^2.
SphereMasses equivalent_sphere_masses(const std::vector<Sphere>& spheres, double mass,
                                      const Eigen::Matrix3d& inertia);

}  // namespace clumpkit::shape
