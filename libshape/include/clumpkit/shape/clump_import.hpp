#pragma once
// Reading sphere lists that other tools write, to compute their true union properties.
#include "clumpkit/shape/sphere_union.hpp"
#include "clumpkit/shape/units.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace clumpkit::shape {

enum class ImportFormat { liggghts, lammps, yade, csv };

ImportFormat parse_import_format(const std::string& name);  // throws clumpkit::Error listing them
std::vector<std::string> import_format_names();

// The spheres of a file, and what the reader noticed but could keep (said to the user).
struct ImportedSpheres {
  std::vector<Sphere> spheres;
  std::vector<std::string> notes;
};

// liggghts: "x y z r [atom type]" lines (the type is not kept, and that said), # comments;
// lammps: a molecule file ("N atoms" header; Coords and Diameters sections, ids 1 to N, once
// each); yade: textClumps "x y z r clumpId" (one clump); csv: "x,y,z,r", or any columns under a
// header naming x, y, z, r once each. Lengths in `unit`. Throws clumpkit::Error naming the line
// and the field for malformed input, extra columns, non-positive radii, non-finite values or an
// empty list.
ImportedSpheres import_spheres(const std::filesystem::path& path, ImportFormat format, LengthUnit unit = LengthUnit::m);

// The body mass a LAMMPS molecule file states in its header (`M mass`), in kg: the file's length
// unit names its LAMMPS unit style (m: si, mass in kg; cm: cgs, mass in g). `note` says what was
// taken or why nothing was (no header line, or a length unit no LAMMPS style has).
struct StatedMass {
  std::optional<double> kg;
  std::string note;
};
StatedMass lammps_molecule_mass(const std::filesystem::path& path, LengthUnit unit = LengthUnit::m);

}  // namespace clumpkit::shape
