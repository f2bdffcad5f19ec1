#pragma once
// Repair: exact fixes first (weld, drop degenerate faces, stitch, orient outward); where the
// mesh stays open or self-intersecting, CGAL's 3D alpha wrap with a stated alpha and offset.
#include "clumpkit/shape/mesh.hpp"
#include "clumpkit/shape/mesh_health.hpp"

#include <string>
#include <vector>

namespace clumpkit::shape {

struct RepairOptions {
  double weld_tolerance = 0;   // m; vertices closer than this are merged (0: exact duplicates only)
  double alpha = 0;            // m; alpha-wrap ball radius (0: the larger of bounding-box diagonal / 100 and 1.5 x the widest hole)
  double offset = 0;           // m; alpha-wrap offset (0: bounding-box diagonal / 3000)
  bool allow_wrap = true;      // fall back to alpha wrapping when exact fixes are not enough
};

struct RepairReport {
  MeshHealth before, after;
  std::vector<std::string> actions;  // what was done, in order
  bool wrapped = false;
  double alpha = 0, offset = 0;      // used by the wrap, m
  double volume_before = 0;          // signed volume of the input as given, m^3
  double volume_after = 0;           // m^3
};

Mesh repair_mesh(const Mesh& mesh, const RepairOptions& options, RepairReport* report = nullptr);

}  // namespace clumpkit::shape
