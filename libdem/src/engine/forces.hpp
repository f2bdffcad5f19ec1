#pragma once
// The force evaluation's entry for the integrator (integrate.cpp), private to libdem/src.
#include "clumpkit/dem/engine/world.hpp"

namespace clumpkit::dem {

// compute_forces, then each free body's half kick by its new loads (v += half_dt F / m,
// L += half_dt T) in the same pass over the bodies; half_dt 0: no kick.
void compute_forces_then_kick(World& w, double half_dt);

}  // namespace clumpkit::dem
