#include "clumpkit/error.hpp"
#include "clumpkit/shape/mesh_health.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

using namespace clumpkit;
using namespace clumpkit::shape;

TEST(MeshHealth, ClosedBoxIsASolid) {
  const MeshHealth h = mesh_health(test::box(1, 2, 3));
  EXPECT_TRUE(h.closed_solid());
  EXPECT_TRUE(h.problems().empty());
  EXPECT_EQ(h.components, 1u);
  EXPECT_NEAR(h.signed_volume, 6, 1e-12);
}

TEST(MeshHealth, OpenMeshHasBorderEdges) {
  Mesh m = test::box(1, 1, 1);
  m.faces.pop_back();
  const MeshHealth h = mesh_health(m);
  EXPECT_FALSE(h.watertight());
  EXPECT_EQ(h.border_edges, 3u);
  EXPECT_FALSE(h.closed_solid());
  ASSERT_FALSE(h.problems().empty());
  EXPECT_NE(h.problems()[0].find("open"), std::string::npos);
}

TEST(MeshHealth, InvertedMeshIsDetectedAndFlippedWithWarning) {
  Mesh m = test::box(1, 1, 1);
  flip_orientation(m);
  const MeshHealth h = mesh_health(m);
  EXPECT_TRUE(h.inverted());
  EXPECT_FALSE(h.closed_solid());
  std::string warning;
  require_closed_solid(m, "box", &warning);
  EXPECT_NE(warning.find("inward"), std::string::npos);
  EXPECT_TRUE(mesh_health(m).closed_solid());
}

TEST(MeshHealth, InconsistentWinding) {
  Mesh m = test::box(1, 1, 1);
  std::swap(m.faces[0][1], m.faces[0][2]);
  const MeshHealth h = mesh_health(m);
  EXPECT_EQ(h.misoriented_edges, 3u);
  EXPECT_FALSE(h.closed_solid());
}

TEST(MeshHealth, NonManifoldEdge) {
  Mesh m = test::box(1, 1, 1);
  m.vertices.emplace_back(0.5, -1, 0.5);
  m.faces.push_back({0, 1, 8});
  const MeshHealth h = mesh_health(m);
  EXPECT_EQ(h.non_manifold_edges, 1u);
  EXPECT_FALSE(h.manifold());
}

TEST(MeshHealth, DegenerateFace) {
  Mesh m = test::box(1, 1, 1);
  m.faces.push_back({0, 0, 1});
  EXPECT_EQ(mesh_health(m).degenerate_faces, 1u);
}

TEST(MeshHealth, SelfIntersection) {
  const MeshHealth h = mesh_health(test::overlapping_cubes());
  EXPECT_TRUE(h.watertight());
  EXPECT_TRUE(h.self_intersection_checked);
  EXPECT_GT(h.self_intersecting_pairs, 0u);
  EXPECT_EQ(h.components, 2u);
  EXPECT_FALSE(h.closed_solid());
}

TEST(MeshHealth, RequireClosedSolidListsProblems) {
  Mesh m = test::box(1, 1, 1);
  m.faces.pop_back();
  try {
    require_closed_solid(m, "'seed.stl'", nullptr);
    FAIL() << "open mesh accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'seed.stl' is not a closed solid"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("mesh repair"), std::string::npos);
  }
}
