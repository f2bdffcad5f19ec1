#pragma once
// Time integration: velocity Verlet for translation; for rotation a half kick of the angular
// momentum by the torque, then the exact-splitting free-body rotation of Dullweber, Reich &
// Leimkuhler (1997), which keeps |L| and the kinetic energy of a free asymmetric body.
// The stages of a step, one file each in libdem/src: neighbours.cpp (the Verlet list) →
// contact_response.hpp (geometry → laws, the rolling dispatch) → forces.cpp (threaded pair
// assembly) → wall_contacts.cpp (planes and meshes) → integrate.cpp (this header's step).
#include "clumpkit/dem/engine/world.hpp"

namespace clumpkit::dem {

void compute_forces(World& w);  // contacts (Verlet list), gravity, rolling friction
void step(World& w);            // one time step of w.dt

// The total force on each wall at the last force evaluation (the reactions of its contacts,
// summed in sphere order), computed when asked for: a step does not need them.
struct WallReactions {
  std::vector<Eigen::Vector3d> planes, meshes;
};
WallReactions wall_reactions(const World& w);

}  // namespace clumpkit::dem
