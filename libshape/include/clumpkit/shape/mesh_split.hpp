#pragma once
// The separate solids of a closed mesh, and the volume of an open one.
//
// A shell is a vertex-connected piece of the surface. An outward shell (positive signed volume)
// bounds a solid; an inward one is a cavity and belongs to the smallest solid around it (a
// hollow seed is one solid of two shells). A clump is one rigid body, so a mesh of two solids
// is two particles, not one.
#include "clumpkit/shape/mesh.hpp"

#include <vector>

namespace clumpkit::shape {

// Each solid with its cavities, largest volume first; one mesh for a mesh of one solid.
std::vector<Mesh> split_solids(const Mesh& mesh);

// The mesh with its border closed by a fan of triangles to one apex, the centroid of the border's
// vertices: exact for one planar hole, and for a closed surface whose faces are not welded. A
// watertight mesh comes back unchanged.
Mesh closed_by_fans(const Mesh& mesh);

// The volume a surface encloses, m^3: the signed volume of closed_by_fans(mesh), so an open
// mesh has one volume wherever it lies (the plain signed volume of an open mesh depends on the
// origin).
double enclosed_volume(const Mesh& mesh);

}  // namespace clumpkit::shape
