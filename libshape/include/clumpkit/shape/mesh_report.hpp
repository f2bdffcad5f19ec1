#pragma once
// `clumpkit mesh info --json`: a mesh's properties and health as one JSON object, SI units.
#include "clumpkit/shape/mesh_health.hpp"
#include "clumpkit/shape/mesh_properties.hpp"

#include <string>

namespace clumpkit::shape {

// `open`: the mesh has a border, and its volume, centroid and inertia are those of the mesh closed
// by a fan to its border's centroid (said in the object).
std::string mesh_info_json(const MeshProperties& p, const MeshHealth& h, const std::string& file,
                           const std::string& file_units, bool open);

}  // namespace clumpkit::shape
