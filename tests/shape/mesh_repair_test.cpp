#include "clumpkit/error.hpp"
#include "clumpkit/shape/mesh_properties.hpp"
#include "clumpkit/shape/mesh_repair.hpp"
#include "clumpkit/shape/seed_shapes.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

using namespace clumpkit;
using namespace clumpkit::shape;

TEST(MeshRepair, CleanMeshIsUntouched) {
  RepairReport rep;
  const Mesh out = repair_mesh(test::box(1, 2, 3), {}, &rep);
  EXPECT_TRUE(rep.after.closed_solid());
  EXPECT_FALSE(rep.wrapped);
  EXPECT_NEAR(rep.volume_after, 6, 1e-12);
}

TEST(MeshRepair, InvertedIsOrientedOutward) {
  Mesh m = test::box(1, 2, 3);
  flip_orientation(m);
  RepairReport rep;
  repair_mesh(m, {}, &rep);
  EXPECT_TRUE(rep.after.closed_solid());
  EXPECT_FALSE(rep.wrapped);
  EXPECT_NEAR(rep.volume_before, -6, 1e-12);
  EXPECT_NEAR(rep.volume_after, 6, 1e-12);
}

TEST(MeshRepair, UnweldedSoupIsWeldedExactly) {
  // Every triangle with its own corners, as a careless STL writer leaves them, nudged by 1e-9.
  const Mesh box = test::box(1, 1, 1);
  Mesh soup;
  int k = 0;
  for (const auto& f : box.faces) {
    for (int c = 0; c < 3; ++c) soup.vertices.push_back(box.vertices[f[c]] + Eigen::Vector3d::Constant(1e-9 * (k % 3)));
    soup.faces.push_back({k, k + 1, k + 2});
    k += 3;
  }
  EXPECT_FALSE(mesh_health(soup).watertight());
  RepairOptions opt;
  opt.weld_tolerance = 1e-6;
  RepairReport rep;
  const Mesh out = repair_mesh(soup, opt, &rep);
  EXPECT_TRUE(rep.after.closed_solid());
  EXPECT_FALSE(rep.wrapped);
  EXPECT_EQ(out.vertices.size(), 8u);
  EXPECT_NEAR(rep.volume_after, 1, 1e-8);
}

TEST(MeshRepair, HoleIsClosedByAlphaWrap) {
  Mesh m = make_seed(seed_defaults(SeedKind::wheat), {48, 32});
  const double v0 = mesh_properties(m).volume;
  m.faces.erase(m.faces.begin() + 500, m.faces.begin() + 504);  // a hole of a few faces
  RepairReport rep;
  const Mesh out = repair_mesh(m, {}, &rep);
  EXPECT_FALSE(rep.before.watertight());
  EXPECT_TRUE(rep.wrapped);
  EXPECT_GT(rep.alpha, 0);
  EXPECT_TRUE(rep.after.closed_solid());
  EXPECT_NEAR(mesh_properties(out).volume / v0, 1, 0.05);
}

TEST(MeshRepair, SelfIntersectingUnionIsWrapped) {
  RepairReport rep;
  const Mesh out = repair_mesh(test::overlapping_cubes(), {}, &rep);
  EXPECT_TRUE(rep.wrapped);
  EXPECT_TRUE(rep.after.closed_solid());
  EXPECT_NEAR(mesh_properties(out).volume / 1.875, 1, 0.03);  // union: 2 - 1/8
}

TEST(MeshRepair, NoWrapLeavesOpenMeshOpen) {
  Mesh m = test::box(1, 1, 1);
  m.faces.pop_back();
  RepairOptions opt;
  opt.allow_wrap = false;
  RepairReport rep;
  repair_mesh(m, opt, &rep);
  EXPECT_FALSE(rep.after.closed_solid());
  EXPECT_FALSE(rep.wrapped);
}

// Issue 15, bug 5: a repair that changes the shape is refused with the numbers, unless forced.
TEST(MeshRepair, AWrapThatFillsConcavitiesIsRefusedUnlessForced) {
  RepairOptions opt;
  opt.alpha = 1.0;  // as wide as the cubes: the wrap bridges the notches of the union
  try {
    repair_mesh(test::overlapping_cubes(), opt);
    ADD_FAILURE() << "a wrap that bridged the concavities was accepted";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("volume 2 ->"), std::string::npos) << what;
    EXPECT_NE(what.find("limit 10 %"), std::string::npos) << what;
    EXPECT_NE(what.find("smaller --alpha"), std::string::npos) << what;
  }
  opt.force = true;
  RepairReport rep;
  repair_mesh(test::overlapping_cubes(), opt, &rep);
  EXPECT_GT(rep.volume_after, 1.1 * 2);  // what was refused: more than 10 % over the input's volume
}

TEST(MeshRepair, OpenMeshVolumeIsTheFanClosedVolumeWhereverItLies) {
  Mesh m = transformed(test::box(1, 2, 3), Eigen::Matrix3d::Identity(), Eigen::Vector3d(40, -20, 9));
  m.faces.pop_back();
  RepairReport rep;
  repair_mesh(m, {}, &rep);
  EXPECT_NEAR(rep.volume_before, 6, 1e-9);  // the plain signed sum would be off by the missing face's cone
}
