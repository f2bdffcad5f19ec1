// The real clumpkit binary, end to end: mesh info / check / repair / seed, and bad input.
#include "clumpkit/shape/mesh.hpp"
#include "clumpkit/shape/mesh_io.hpp"
#include "support/run_command.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace clumpkit;
using test::run_clumpkit;

namespace {
const auto q = test::shell_quote;
}  // namespace

TEST(CliMesh, VersionAndHelp) {
  auto r = run_clumpkit("--version");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("clumpkit 0."), std::string::npos);
  r = run_clumpkit("--help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("mesh"), std::string::npos);
  r = run_clumpkit("mesh info --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("--units"), std::string::npos);
}

TEST(CliMesh, UsageErrorsExit2) {
  EXPECT_EQ(run_clumpkit("").status, 2);
  EXPECT_EQ(run_clumpkit("frobnicate").status, 2);
  auto r = run_clumpkit("mesh info");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("error:"), std::string::npos);
  EXPECT_EQ(run_clumpkit("mesh info x.stl --units furlong").status, 2);
}

TEST(CliMesh, InfoJsonOfShippedSesame) {
  const auto r = run_clumpkit("mesh info " + test::source_path("meshes/sesame.stl") + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"volume", "area", "centroid", "principal_moments", "dimensions", "watertight"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_NEAR(j["volume"].get<double>() / 2.6491e-9, 1, 0.02);
  EXPECT_NEAR(j["dimensions"]["length"].get<double>() / 3.254e-3, 1, 0.01);
  EXPECT_TRUE(j["watertight"].get<bool>());
  const auto pm = j["principal_moments"];
  EXPECT_LE(pm[0].get<double>(), pm[1].get<double>());
  EXPECT_LE(pm[1].get<double>(), pm[2].get<double>());
}

TEST(CliMesh, InfoTextSaysTheUnits) {
  const auto dir = test::scratch_dir();
  shape::save_mesh(test::box(2, 1, 1), dir / "box.off", shape::LengthUnit::m);
  const auto r = run_clumpkit("mesh info " + q(dir / "box.off") + " --units m");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("coordinates read as m;"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("volume                2 m^3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("closed solid        yes"), std::string::npos) << r.out;
}

TEST(CliMesh, AMeshInMetresReadAsMillimetresIsNamedWithTheUnitThatFits) {
  const auto dir = test::scratch_dir();
  const shape::Mesh sesame = shape::load_mesh(test::source_path("meshes/sesame.stl"));
  shape::save_mesh(sesame, dir / "in_metres.stl", shape::LengthUnit::m);
  for (const std::string& cmd : {std::string("mesh info "), "fit -n 2 -q --no-preview --volume-samples 15000 --surface-samples 1500 -o " + q(dir / "c.json") + " "}) {
    const auto r = run_clumpkit(cmd + q(dir / "in_metres.stl"));
    EXPECT_NE(r.err.find("3.25 µm across read as mm"), std::string::npos) << cmd << r.err;
    EXPECT_NE(r.err.find("give --units m"), std::string::npos) << cmd << r.err;
  }
  auto r = run_clumpkit("mesh info " + q(dir / "in_metres.stl") + " --units m");
  EXPECT_EQ(r.err.find("implausible"), std::string::npos) << r.err;
  r = run_clumpkit("mesh info " + test::source_path("meshes/sesame.stl"));
  EXPECT_EQ(r.err.find("implausible"), std::string::npos) << r.err;
}

TEST(CliMesh, CheckExitStatus) {
  const auto dir = test::scratch_dir();
  shape::Mesh m = test::box(1, 1, 1);
  shape::save_mesh(m, dir / "good.stl");
  EXPECT_EQ(run_clumpkit("mesh check " + q(dir / "good.stl")).status, 0);
  m.faces.pop_back();
  shape::save_mesh(m, dir / "open.stl");
  const auto r = run_clumpkit("mesh check " + q(dir / "open.stl"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("open: 3 border edges"), std::string::npos) << r.out;
}

TEST(CliMesh, RepairInvertedAndOpen) {
  const auto dir = test::scratch_dir();
  shape::Mesh m = test::box(1, 1, 1);
  shape::flip_orientation(m);
  shape::save_mesh(m, dir / "inverted.obj");
  auto r = run_clumpkit("mesh repair " + q(dir / "inverted.obj") + " -o " + q(dir / "fixed.stl"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("oriented the faces outward"), std::string::npos) << r.out;
  EXPECT_EQ(run_clumpkit("mesh check " + q(dir / "fixed.stl")).status, 0);

  r = run_clumpkit("mesh seed wheat --rings 40 --segments 24 -o " + q(dir / "wheat.obj"));
  ASSERT_EQ(r.status, 0) << r.err;
  shape::Mesh w = shape::load_mesh(dir / "wheat.obj");
  w.faces.erase(w.faces.begin() + 100);
  shape::save_mesh(w, dir / "holed.ply");
  r = run_clumpkit("mesh repair " + q(dir / "holed.ply") + " -o " + q(dir / "wrapped.stl"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("alpha-wrapped (alpha"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("volume "), std::string::npos) << r.out;
  EXPECT_EQ(run_clumpkit("mesh check " + q(dir / "wrapped.stl")).status, 0);

  r = run_clumpkit("mesh repair " + q(dir / "holed.ply") + " --no-wrap -o " + q(dir / "nowrap.stl"));
  EXPECT_EQ(r.status, 1);
  EXPECT_FALSE(std::filesystem::exists(dir / "nowrap.stl"));
}

TEST(CliMesh, SeedWritesEveryKind) {
  const auto dir = test::scratch_dir();
  for (const char* kind : {"sesame", "ellipsoid", "soybean", "maize", "rice", "wheat"}) {
    const auto out = dir / (std::string(kind) + ".stl");
    const auto r = run_clumpkit(std::string("mesh seed ") + kind + " --rings 30 --segments 20 -o " + q(out));
    ASSERT_EQ(r.status, 0) << kind << r.err;
    EXPECT_EQ(run_clumpkit("mesh check " + q(out)).status, 0) << kind;
  }
  auto r = run_clumpkit("mesh seed ellipsoid --length 4 --width 2 --thickness 1 -o " + q(dir / "e.stl"));
  EXPECT_NE(r.out.find("L 4.0000 x W 2.0000 x T 1.0000 mm"), std::string::npos) << r.out;
  r = run_clumpkit("mesh seed peanut -o " + q(dir / "p.stl"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("unknown seed kind 'peanut'"), std::string::npos);
  r = run_clumpkit("mesh seed rice --width 9 -o " + q(dir / "r.stl"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("L >= W >= T"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "p.stl"));
  EXPECT_FALSE(std::filesystem::exists(dir / "r.stl"));
}

TEST(CliMesh, BadInputsGiveClearErrors) {
  const auto dir = test::scratch_dir();
  test::write_text(dir / "empty.stl", "");
  test::write_text(dir / "noise.stl", std::string(300, '\x07') + "\x01\x02\x03");
  test::write_text(dir / "seed.xyz", "1 2 3");
  test::write_text(dir / "nofaces.obj", "v 0 0 0\nv 1 0 0\n");
  test::write_text(dir / "nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n");
  const std::pair<const char*, const char*> cases[] = {
      {"missing.stl", "no such file"}, {"empty.stl", "is empty"},  {"noise.stl", "cut short or not an STL"},
      {"seed.xyz", "unknown mesh format"}, {"nofaces.obj", "no triangle faces"}, {"nan.off", "non-finite"}};
  for (const auto& [file, message] : cases) {
    for (const char* cmd : {"mesh info ", "mesh check ", "mesh repair "}) {
      SCOPED_TRACE(std::string(cmd) + file);
      const auto out = dir / "out.stl";
      const auto r = run_clumpkit(cmd + q(dir / file) + (std::string(cmd) == "mesh repair " ? " -o " + q(out) : ""));
      EXPECT_EQ(r.status, 1);
      EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
      EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
      EXPECT_FALSE(std::filesystem::exists(out));
    }
  }
}

TEST(CliMesh, InvertedMeshWarnsInInfo) {
  const auto dir = test::scratch_dir();
  shape::Mesh m = test::box(1, 1, 1);
  shape::flip_orientation(m);
  shape::save_mesh(m, dir / "inv.off", shape::LengthUnit::m);
  const auto r = run_clumpkit("mesh info " + q(dir / "inv.off") + " --units m");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.err.find("warning:"), std::string::npos);
  EXPECT_NE(r.out.find("volume                1 m^3"), std::string::npos) << r.out;
}

// Issue 15, bug 3: a mesh of two solids passes `mesh check` as a closed solid but is two
// particles; `mesh split` writes each, `fit` refuses it unless --allow-components.
TEST(CliMesh, TwoSolidsAreSaidSplitAndRefusedByFit) {
  const auto dir = test::scratch_dir();
  shape::save_mesh(test::joined(test::ball(1), test::ball(0.8, {3.5, 0, 0})), dir / "two.stl");
  auto r = run_clumpkit("mesh check " + q(dir / "two.stl"));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("2 separate solids"), std::string::npos) << r.out;
  r = run_clumpkit("mesh split " + q(dir / "two.stl") + " -o " + q(dir / "piece.stl"));
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* piece : {"piece-1.stl", "piece-2.stl"}) {
    EXPECT_EQ(run_clumpkit("mesh check " + q(dir / piece)).status, 0) << piece;
  }
  EXPECT_GT(shape::load_mesh(dir / "piece-1.stl").faces.size(), 0u);
  EXPECT_FALSE(std::filesystem::exists(dir / "piece-3.stl"));
  r = run_clumpkit("fit " + q(dir / "two.stl") + " -n 6 -q --no-preview -o " + q(dir / "c.json"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("2 separate solids"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("mesh split"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "c.json"));
  r = run_clumpkit("fit " + q(dir / "two.stl") +
                   " -n 6 -q --no-preview --allow-components --volume-samples 15000 --surface-samples 1500 -o " +
                   q(dir / "c.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("2 separate groups"), std::string::npos) << r.out;
}

// Issue 15, bug 5: a repair that changes the shape is refused with the numbers; --force writes it.
TEST(CliMesh, RepairThatChangesTheShapeIsRefusedUnlessForced) {
  const auto dir = test::scratch_dir();
  shape::save_mesh(test::overlapping_cubes(), dir / "cubes.stl");
  auto r = run_clumpkit("mesh repair " + q(dir / "cubes.stl") + " --alpha 1000 -o " + q(dir / "out.stl"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("changed the shape"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out.stl"));
  r = run_clumpkit("mesh repair " + q(dir / "cubes.stl") + " --alpha 1000 --force -o " + q(dir / "out.stl"));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("area "), std::string::npos) << r.out;
}

// Issue 15, bug 5: `mesh info` and `mesh repair` give one volume for one open mesh.
TEST(CliMesh, InfoAndRepairAgreeOnAnOpenMeshVolume) {
  const auto dir = test::scratch_dir();
  shape::Mesh m = shape::transformed(test::box(1, 2, 3), Eigen::Matrix3d::Identity(), Eigen::Vector3d(5, 7, -3));
  m.faces.pop_back();
  shape::save_mesh(m, dir / "open.stl");
  auto r = run_clumpkit("mesh info " + q(dir / "open.stl") + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["volume"].get<double>(), 6, 1e-9);  // SI: the box is 1 x 2 x 3 m
  r = run_clumpkit("mesh repair " + q(dir / "open.stl") + " -o " + q(dir / "closed.stl"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("volume 6e+09 -> "), std::string::npos) << r.out;
}
