#pragma once
// Sums over a world's bodies: its energy, its mean speed, its angular momentum.
#include "clumpkit/dem/engine/world.hpp"

#include <Eigen/Dense>

namespace clumpkit::dem {

double kinetic_energy(const World& w);  // translational + rotational, free bodies
double rms_speed(const World& w);  // sqrt(2 KE / M) over all bodies: the rest rule of piles and meters
Eigen::Vector3d total_angular_momentum(const World& w);  // about the origin

}  // namespace clumpkit::dem
