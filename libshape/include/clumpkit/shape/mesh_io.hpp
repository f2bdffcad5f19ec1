#pragma once
// Reading meshes (any format assimp reads) and writing them (STL, OBJ, PLY, OFF), with units
// converted at this boundary only.
#include "clumpkit/shape/mesh.hpp"
#include "clumpkit/shape/units.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace clumpkit::shape {

struct LoadReport {
  std::size_t input_faces = 0;        // faces as stored in the file (before triangulation)
  std::size_t non_triangles = 0;      // polygons that were triangulated
  std::size_t dropped_primitives = 0; // points and lines ignored
  std::size_t merged_vertices = 0;    // exact duplicates merged
  std::vector<std::string> warnings;
};

// Loads every triangle of the file, scaled from `unit` to metres, with exactly coincident
// vertices merged; a size implausible for a particle in that unit is a warning of the report
// (implausible_size_warning). Throws clumpkit::Error for a missing, empty, unreadable or oversized file,
// an unknown format, a mesh with no faces, or non-finite coordinates.
Mesh load_mesh(const std::filesystem::path& path, LengthUnit unit = LengthUnit::mm, LoadReport* report = nullptr);

// "" when the mesh's longest extent is a plausible particle's (0.05 mm to 0.5 m); else a warning
// with the size and the --units that would make it one (a mesh in metres read as millimetres is a
// few micrometres long).
std::string implausible_size_warning(const Mesh& mesh, LengthUnit unit);

// Writes the mesh in the format named by the extension (.stl binary, .obj, .ply, .off),
// converting metres to `unit`; atomic (temporary file, then rename).
void save_mesh(const Mesh& mesh, const std::filesystem::path& path, LengthUnit unit = LengthUnit::mm);
// The bytes save_mesh would write for the extension `ext` (".stl", ".obj", ".ply", ".off").
std::string encode_mesh(const Mesh& mesh, const std::string& ext, LengthUnit unit = LengthUnit::mm);
// As save_mesh, but STL in its ASCII form.
void save_mesh_ascii_stl(const Mesh& mesh, const std::filesystem::path& path, LengthUnit unit = LengthUnit::mm);

}  // namespace clumpkit::shape
