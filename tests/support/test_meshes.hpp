#pragma once
// Small closed meshes with known mass properties, and scratch directories, for tests.
#include "clumpkit/shape/mesh.hpp"

#include <filesystem>
#include <string>

namespace clumpkit::test {

// Axis-aligned box [0,a] x [0,b] x [0,c], outward oriented, 12 triangles.
shape::Mesh box(double a, double b, double c);
// Tetrahedron with corners 0, e_x, e_y, e_z (scaled by s), outward oriented.
shape::Mesh unit_tetrahedron(double s = 1.0);
// A fresh empty directory under the system temp dir, named after the running test.
std::filesystem::path scratch_dir();
// Writes text (or bytes) to a file.
void write_text(const std::filesystem::path& path, const std::string& text);

}  // namespace clumpkit::test
