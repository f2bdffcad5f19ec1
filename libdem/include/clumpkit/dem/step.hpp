#pragma once
// Time integration: velocity Verlet for translation; for rotation a half kick of the angular
// momentum by the torque, then the exact-splitting free-body rotation of Dullweber, Reich &
// Leimkuhler (1997), which keeps |L| and the kinetic energy of a free asymmetric body.
#include "clumpkit/dem/world.hpp"

namespace clumpkit::dem {

void compute_forces(World& w);  // contacts (linked cells), gravity, rolling friction
void step(World& w);            // one time step of w.dt
double kinetic_energy(const World& w);
Eigen::Vector3d total_angular_momentum(const World& w);  // about the origin

}  // namespace clumpkit::dem
