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
