#pragma once
// The Verlet neighbour list of a World (contact_state.hpp): when to rebuild it and how.
#include "clumpkit/dem/engine/world.hpp"
#include "engine/contact_state.hpp"
#include "engine/threads.hpp"

namespace clumpkit::dem {

// True when contacts.body_first still says which spheres are whose (the list was built for
// these spheres; bodies reordered or removed reset it).
inline bool body_spheres_known(const World& w) {
  return w.contacts->built_for == w.spheres.size() && w.contacts->body_first.size() == w.bodies.size() + 1;
}

// True when a sphere or a mesh wall may have closed the skin since the last build (or the
// spheres changed). `displacement2`: the largest squared distance a sphere has moved since the
// build (place_spheres finds it); negative when not known, and the list is rebuilt.
bool needs_rebuild(const World& w, double displacement2);
// Rebuilds the pair list, the partner index, the mesh candidates and the wall slots, carrying
// every contact history over.
void build_neighbours(World& w);

}  // namespace clumpkit::dem
