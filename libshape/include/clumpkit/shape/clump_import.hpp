#pragma once
// Reading sphere lists that other tools write, to compute their true union properties.
#include "clumpkit/shape/sphere_union.hpp"
#include "clumpkit/shape/units.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace clumpkit::shape {

enum class ImportFormat { liggghts, lammps, yade, csv };

ImportFormat parse_import_format(const std::string& name);  // throws clumpkit::Error listing them
std::vector<std::string> import_format_names();

// liggghts: "x y z r" lines (a 5th column is ignored), # comments; lammps: a molecule file
// (Coords and Diameters sections); yade: textClumps "x y z r clumpId" (one clump); csv:
// "x,y,z,r" with an optional header. Lengths in `unit`. Throws clumpkit::Error naming the
// line for malformed input, non-positive radii, non-finite values, or an empty list.
std::vector<Sphere> import_spheres(const std::filesystem::path& path, ImportFormat format,
                                   LengthUnit unit = LengthUnit::m);

}  // namespace clumpkit::shape
