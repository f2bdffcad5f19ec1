#pragma once
// A picture of a clump: three orthographic views (top x-y, front x-z, side y-z) of the body
// frame, the spheres as circles over the mesh's silhouette outline.
#include "clumpkit/shape/clump.hpp"
#include "clumpkit/shape/mesh.hpp"

#include <string>

namespace clumpkit::shape {

// `mesh` (in its own frame, may be null) is laid into the body frame with the clump's transform.
std::string clump_preview_svg(const Clump& clump, const Mesh* mesh, const std::string& title);

}  // namespace clumpkit::shape
