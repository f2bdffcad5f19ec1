#pragma once
// A sphere's contacts with the plane walls near it and the triangles of the mesh walls the
// neighbour list found for it, each carrying its history in the sphere's wall slots.
#include "clumpkit/dem/engine/world.hpp"
#include "engine/contact_state.hpp"

#include <cstddef>
#include <vector>

namespace clumpkit::dem {

// Sphere i (one of contacts.wall_spheres) against its near planes and candidate mesh triangles,
// with the pair constants `table` (materials x materials); raises max_overlap to its largest
// overlap / radius. Forces and torques stay in the slots: compute_forces sums them.
void wall_contacts(World& w, const std::vector<PairParameters>& table, std::size_t i, double& max_overlap);

}  // namespace clumpkit::dem
