#include "clumpkit/error.hpp"
#include "clumpkit/shape/mesh_io.hpp"
#include "clumpkit/shape/mesh_properties.hpp"
#include "clumpkit/shape/seed_shapes.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <random>

using namespace clumpkit;
using namespace clumpkit::shape;

namespace {
using test::expect_error;


Mesh wheat() { return make_seed(seed_defaults(SeedKind::wheat), {24, 16}); }

}  // namespace

TEST(MeshIO, SameSolidFromEveryFormat) {
  const auto dir = test::scratch_dir();
  const Mesh m = wheat();
  const MeshProperties ref = mesh_properties(m);
  save_mesh_ascii_stl(m, dir / "ascii.stl");
  for (const char* name : {"binary.stl", "mesh.obj", "mesh.ply", "mesh.off"}) save_mesh(m, dir / name);
  for (const char* name : {"ascii.stl", "binary.stl", "mesh.obj", "mesh.ply", "mesh.off"}) {
    SCOPED_TRACE(name);
    const Mesh back = load_mesh(dir / name, LengthUnit::mm);
    EXPECT_EQ(back.faces.size(), m.faces.size());
    EXPECT_EQ(back.vertices.size(), m.vertices.size());  // STL's unshared corners are welded again
    const MeshProperties p = mesh_properties(back);
    const double tol = 1e-6;  // assimp reads coordinates as float32 (ai_real)
    EXPECT_NEAR(p.volume / ref.volume, 1, tol);
    EXPECT_NEAR(p.area / ref.area, 1, tol);
    EXPECT_NEAR(p.principal.moments[0] / ref.principal.moments[0], 1, 10 * tol);
    EXPECT_NEAR(p.principal.moments[2] / ref.principal.moments[2], 1, 10 * tol);
    EXPECT_NEAR((p.centroid - ref.centroid).norm() / ref.equivalent_diameter, 0, tol);
  }
}

TEST(MeshIO, UnitsConvertAtTheBoundary) {
  const auto dir = test::scratch_dir();
  save_mesh(test::box(0.003, 0.002, 0.001), dir / "box.off", LengthUnit::mm);  // written as 3 x 2 x 1 mm
  EXPECT_NEAR(mesh_properties(load_mesh(dir / "box.off", LengthUnit::mm)).volume, 6e-9, 1e-20);
  EXPECT_NEAR(mesh_properties(load_mesh(dir / "box.off", LengthUnit::cm)).volume, 6e-6, 1e-17);
  EXPECT_NEAR(mesh_properties(load_mesh(dir / "box.off", LengthUnit::m)).volume, 6.0, 1e-11);
  EXPECT_NEAR(mesh_properties(load_mesh(dir / "box.off", LengthUnit::in)).volume, 6 * std::pow(0.0254, 3), 1e-14);
}

TEST(MeshIO, QuadsAreTriangulated) {
  const auto dir = test::scratch_dir();
  test::write_text(dir / "cube.obj",
                   "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                   "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  const Mesh m = load_mesh(dir / "cube.obj", LengthUnit::m);
  EXPECT_EQ(m.faces.size(), 12u);
  EXPECT_NEAR(mesh_properties(m).volume, 1.0, 1e-12);
}

TEST(MeshIO, MissingFile) { expect_error([] { load_mesh("/nonexistent/seed.stl"); }, "no such file"); }

TEST(MeshIO, EmptyFile) {
  const auto dir = test::scratch_dir();
  test::write_text(dir / "empty.stl", "");
  expect_error([&] { load_mesh(dir / "empty.stl"); }, "is empty");
}

TEST(MeshIO, RandomBytes) {
  const auto dir = test::scratch_dir();
  std::mt19937 rng(7);
  std::string bytes(4096, '\0');
  for (auto& b : bytes) b = static_cast<char>(rng() & 0xff);
  for (const char* name : {"noise.stl", "noise.ply", "noise.obj", "noise.off"}) {
    SCOPED_TRACE(name);
    test::write_text(dir / name, bytes);
    try {
      const Mesh m = load_mesh(dir / name);
      ADD_FAILURE() << "random bytes loaded as " << m.faces.size() << " faces";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
}

TEST(MeshIO, UnknownFormat) {
  const auto dir = test::scratch_dir();
  test::write_text(dir / "seed.xyz", "1 2 3\n");
  expect_error([&] { load_mesh(dir / "seed.xyz"); }, "unknown mesh format '.xyz'");
  test::write_text(dir / "seed", "1 2 3\n");
  expect_error([&] { load_mesh(dir / "seed"); }, "no file extension");
}

TEST(MeshIO, NoFaces) {
  const auto dir = test::scratch_dir();
  test::write_text(dir / "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  expect_error([&] { load_mesh(dir / "points.obj"); }, "no triangle faces");
  test::write_text(dir / "points.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n");
  expect_error([&] { load_mesh(dir / "points.off"); }, "no valid faces");
}

TEST(MeshIO, NonFiniteCoordinates) {
  const auto dir = test::scratch_dir();
  test::write_text(dir / "nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n");
  expect_error([&] { load_mesh(dir / "nan.off"); }, "non-finite coordinate");
  test::write_text(dir / "inf.ply",
                   "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                   "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\ninf 0 0\n0 1 0\n3 0 1 2\n");
  expect_error([&] { load_mesh(dir / "inf.ply"); }, "non-finite coordinate");
}

TEST(MeshIO, FileFarTooLargeForMemory) {
  const auto dir = test::scratch_dir();
  {
    std::ofstream f(dir / "huge.stl", std::ios::binary);
  }
  std::filesystem::resize_file(dir / "huge.stl", std::uintmax_t(1) << 40);  // sparse 1 TiB
  expect_error([&] { load_mesh(dir / "huge.stl"); }, "too large to read");
  std::filesystem::remove(dir / "huge.stl");
}

TEST(MeshIO, UnwritableOutputLeavesNothing) {
  expect_error([] { save_mesh(test::box(1, 1, 1), "/nonexistent-dir/box.stl"); }, "does not exist");
  const auto dir = test::scratch_dir();
  expect_error([&] { save_mesh(test::box(1, 1, 1), dir / "box.abc"); }, "unknown mesh format");
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

namespace {
// The unit tetrahedron as PLY: ASCII (line ends `eol`, vertex colours, a comment) or binary
// (`big` endian, vertex normals, indices as uint); `count` replaces the last face's list length.
std::string tetra_ply_ascii(const std::string& eol, const std::string& count = "3") {
  std::string s = "ply" + eol + "format ascii 1.0" + eol + "comment from another writer" + eol + "element vertex 4" + eol +
                  "property float x" + eol + "property float y" + eol + "property float z" + eol +
                  "property uchar red" + eol + "element face 4" + eol + "property list uchar int vertex_indices" + eol +
                  "end_header" + eol;
  for (const char* v : {"0 0 0 255", "1.0 0 0 0", "0 1e0 0 7", "0 0 +1 9"}) s += std::string(v) + eol;
  for (const char* f : {"3 0 2 1", "3 0 1 3", "3 0 3 2"}) s += std::string(f) + eol;
  return s + count + " 1 2 3" + eol;
}

// `s` with its first `from` replaced by `to`.
std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  if (at == std::string::npos) throw std::logic_error("no '" + from + "' in the text");
  return s.replace(at, from.size(), to);
}

std::string tetra_ply_binary(bool big, std::uint32_t count = 3) {
  const auto put = [&](std::string& s, const void* p, int n) {
    const char* b = static_cast<const char*>(p);
    for (int k = 0; k < n; ++k) s.push_back(b[big ? n - 1 - k : k]);
  };
  std::string s = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\n"
                  "element face 4\nproperty list uint uint vertex_indices\nend_header\n";
  const float v[4][4] = {{0, 0, 0, 1}, {1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}};
  const std::uint32_t f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (const auto& p : v)
    for (const float c : p) put(s, &c, 4);
  for (int k = 0; k < 4; ++k) {
    const std::uint32_t n = k == 3 ? count : 3;
    put(s, &n, 4);
    for (const auto i : f[k]) put(s, &i, 4);
  }
  return s;
}
}  // namespace

TEST(MeshIO, PlyOfOtherWritersLoads) {
  const auto dir = test::scratch_dir();
  const std::vector<std::pair<std::string, std::string>> files = {
      {"lf.ply", tetra_ply_ascii("\n")}, {"crlf.ply", tetra_ply_ascii("\r\n")},
      {"little.ply", tetra_ply_binary(false)}, {"big.ply", tetra_ply_binary(true)}};
  for (const auto& [name, text] : files) {
    SCOPED_TRACE(name);
    test::write_text(dir / name, text);
    const Mesh m = load_mesh(dir / name, LengthUnit::m);
    EXPECT_EQ(m.faces.size(), 4u);
    EXPECT_NEAR(std::abs(mesh_properties(m).volume), 1.0 / 6, 1e-7);
  }
}

// Found by fuzzing (fuzz/corpus/mesh/ply-list-length-beyond-line.ply): assimp allocates a list's
// items before reading them, so a face line "888888888 0 1 2" asked for 7 GB.
TEST(MeshIO, PlyListsLongerThanWhatHoldsThemAreRefused) {
  const auto dir = test::scratch_dir();
  test::write_text(dir / "a.ply", tetra_ply_ascii("\n", "888888888"));
  expect_error([&] { load_mesh(dir / "a.ply"); }, "line 19: a list of 888888888 items, but the line holds 3 more numbers");
  test::write_text(dir / "b.ply", tetra_ply_ascii("\n", "4"));
  expect_error([&] { load_mesh(dir / "b.ply"); }, "a list of 4 items, but the line holds 3");
  // A list of none is a PLY list, but a face of no corners is not (assimp's triangulation asserted on it).
  test::write_text(dir / "z.ply", tetra_ply_ascii("\n", "0"));
  expect_error([&] { load_mesh(dir / "z.ply"); }, "face 3 has no vertices");
  test::write_text(dir / "c.ply", tetra_ply_ascii("\n", "-1"));
  expect_error([&] { load_mesh(dir / "c.ply"); }, "'-1' is not a list length");
  for (const bool big : {false, true}) {
    SCOPED_TRACE(big);
    test::write_text(dir / "d.ply", tetra_ply_binary(big, 0xAAAAAAA9u));
    expect_error([&] { load_mesh(dir / "d.ply"); }, "list of 2863311529 items, more than the 3 the rest of the file holds");
  }
  // A line short of its properties would make assimp read on into its buffer's stale bytes.
  test::write_text(dir / "e.ply", replaced(tetra_ply_ascii("\n"), "0 0 +1 9", "0 0 +1"));
  expect_error([&] { load_mesh(dir / "e.ply"); }, "line 15 holds 3 numbers, fewer than a 'vertex' element's properties need");
  test::write_text(dir / "f.ply", replaced(tetra_ply_ascii("\n"), "3 0 2 1", "\n3 0 2 1"));
  expect_error([&] { load_mesh(dir / "f.ply"); }, "line 16 is blank where a 'face' element should be");
  test::write_text(dir / "g.ply", replaced(tetra_ply_ascii("\n"), "1.0 0 0 0", "1.x 0 0 0"));
  expect_error([&] { load_mesh(dir / "g.ply"); }, "'1.x' is not a number of the type the header states");
  // A count past what a double holds is read as infinite, not thrown out of the reader.
  test::write_text(dir / "i.ply", replaced(tetra_ply_ascii("\n"), "element vertex 4", "element vertex " + std::string(400, '9')));
  expect_error([&] { load_mesh(dir / "i.ply"); }, "its header states inf vertices");
  const std::string cut = tetra_ply_binary(false);
  test::write_text(dir / "h.ply", cut.substr(0, cut.size() - 6));
  expect_error([&] { load_mesh(dir / "h.ply"); }, "list of 3 items, more than the 1 the rest of the file holds");
}

// Found by fuzzing (fuzz/corpus/mesh/off-count-glued-to-keyword.off): assimp reads a count glued
// to the keyword ("OFF666...") as the vertex count and allocated 34 GB for it; the header is now
// read where assimp reads it, so the count meets the size check.
TEST(MeshIO, OffHeadersAreReadAsAssimpReadsThem) {
  const auto dir = test::scratch_dir();
  const std::string tetra_body = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  for (const std::string header : {"OFF\n4 4 0\n", "OFF4 4 0\n", "OFF 4 4 0 # counts\n", "nOFF 3\n4 4 0\n", "OFF\n4\n4 0\n"}) {
    SCOPED_TRACE(header);
    test::write_text(dir / "t.off", header + tetra_body);
    const Mesh m = load_mesh(dir / "t.off", LengthUnit::m);
    EXPECT_EQ(m.faces.size(), 4u);
    EXPECT_NEAR(std::abs(mesh_properties(m).volume), 1.0 / 6, 1e-7);
  }
  test::write_text(dir / "glued.off", "OFF" + std::string(112, '6') + "\n2\n3\n" + tetra_body);
  expect_error([&] { load_mesh(dir / "glued.off"); }, "its header states 666666");
  test::write_text(dir / "half.off", "OFF\n4.5 4 0\n" + tetra_body);
  expect_error([&] { load_mesh(dir / "half.off"); }, "line 2: the OFF header's vertex count is '4.5', not a whole number");
  test::write_text(dir / "dim.off", "nOFF 4\n4 4 0\n" + tetra_body);
  expect_error([&] { load_mesh(dir / "dim.off"); }, "states vertices of dimension 4");
  test::write_text(dir / "short.off", "OFF\n4\n");
  expect_error([&] { load_mesh(dir / "short.off"); }, "no vertex and face counts after '4'");
  test::write_text(dir / "index.off", "OFF4 4 0\n" + tetra_body.substr(0, tetra_body.size() - 2) + "9\n");
  expect_error([&] { load_mesh(dir / "index.off"); }, "line 9: face 4 names vertex 9");
}
