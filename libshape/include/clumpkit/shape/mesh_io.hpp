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
// vertices merged. Throws clumpkit::Error for a missing, empty, unreadable or oversized file,
// an unknown format, a mesh with no faces, or non-finite coordinates.
Mesh load_mesh(const std::filesystem::path& path, LengthUnit unit = LengthUnit::mm, LoadReport* report = nullptr);

// Writes the mesh in the format named by the extension (.stl binary, .obj, .ply, .off),
// converting metres to `unit`; atomic (temporary file, then rename).
void save_mesh(const Mesh& mesh, const std::filesystem::path& path, LengthUnit unit = LengthUnit::mm);
// The bytes save_mesh would write for the extension `ext` (".stl", ".obj", ".ply", ".off").
std::string encode_mesh(const Mesh& mesh, const std::string& ext, LengthUnit unit = LengthUnit::mm);
// As save_mesh, but STL in its ASCII form.
void save_mesh_ascii_stl(const Mesh& mesh, const std::filesystem::path& path, LengthUnit unit = LengthUnit::mm);

}  // namespace clumpkit::shape
