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
  // A repair that changes the enclosed volume or the surface area by more than these fractions
  // is refused with the numbers (a wrap that entered the holes and made a double-sided shell, an
  // alpha so large that it filled concavities), unless `force`.
  double max_volume_change = 0.10;
  double max_area_change = 0.25;
  bool force = false;
};

struct RepairReport {
  MeshHealth before, after;
  std::vector<std::string> actions;  // what was done, in order
  bool wrapped = false;
  double alpha = 0, offset = 0;      // used by the wrap, m
  double volume_before = 0;          // signed enclosed volume of the input (enclosed_volume: holes closed by fans), m^3
  double volume_after = 0;           // m^3
  double area_before = 0, area_after = 0;  // m^2
};

// Throws clumpkit::Error when no repair is possible, the options are out of bounds, or the result
// changes the volume or area beyond the options' limits (unless force).
Mesh repair_mesh(const Mesh& mesh, const RepairOptions& options, RepairReport* report = nullptr);

}  // namespace clumpkit::shape
