#pragma once
// Time integration: velocity Verlet for translation; for rotation a half kick of the angular
// momentum by the torque, then the exact-splitting free-body rotation of Dullweber, Reich &
// Leimkuhler (1997), which keeps |L| and the kinetic energy of a free asymmetric body.
#include "clumpkit/dem/world.hpp"

namespace clumpkit::dem {

void compute_forces(World& w);  // contacts (Verlet list), gravity, rolling friction
void step(World& w);            // one time step of w.dt
double kinetic_energy(const World& w);
double rms_speed(const World& w);  // sqrt(2 KE / M) over all bodies: the rest rule of piles and meters
Eigen::Vector3d total_angular_momentum(const World& w);  // about the origin

std::size_t contact_count(const World& w);  // touching pairs and wall contacts, last evaluation
// Every contact's history, sorted, independent of the neighbour-list layout (checkpoints).
std::vector<HistoryRecord> contact_histories(const World& w);
// Drops the neighbour list; the next force evaluation rebuilds it with these histories.
void restore_contact_histories(World& w, const std::vector<HistoryRecord>& records);
std::size_t memory_bytes(const World& w);
// Removes the flagged bodies (one flag per body) and their spheres; the others keep their
// order and their contact histories.
void remove_bodies(World& w, const std::vector<char>& drop);  // bodies, spheres, neighbour list and work arrays
// Reorders the bodies (and their spheres) by place, cells of a few clump sizes, x slowest, with
// their forces and contact histories: neighbours end up near in memory and on the same thread.
// step() calls it every w.sort_every steps in worlds of sort_min_spheres spheres or more.
void sort_bodies(World& w);

}  // namespace clumpkit::dem
