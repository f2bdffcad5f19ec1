#pragma once
// What the Verlet neighbour list (libdem/src/neighbours.cpp) tells and does to a world: its
// contacts and their histories, its memory, and the body edits that must keep the list right
// (removal, reordering by place).
#include "clumpkit/dem/engine/world.hpp"

#include <cstddef>
#include <vector>

namespace clumpkit::dem {

std::size_t contact_count(const World& w);  // touching pairs and wall contacts, last evaluation
struct NeighbourListStats {
  long builds = 0;          // builds so far
  std::size_t entries = 0;  // sphere pairs in the list now
  double skin = 0;          // m; 0 before the first build
};
NeighbourListStats neighbour_list_stats(const World& w);
// The contacts of the last evaluation whose overlap is beyond `ratio`: a sphere pressed into a
// wall (overlap / its radius) or into another sphere (overlap / the smaller radius, as
// World::max_overlap_ratio measures it); sphere pairs first, by sphere, then wall contacts.
struct DeepOverlap {
  int sphere = 0;
  int partner = -1;  // the other sphere of a pair, or -1
  int wall = -1;     // of a wall contact: plane index, or planes.size() + mesh index; else -1
  double ratio = 0;
};
std::vector<DeepOverlap> overlaps_beyond(const World& w, double ratio);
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
