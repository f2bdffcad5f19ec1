// The real binary: clumpkit fit and info, end to end, and their bad input.
#include "support/run_command.hpp"
#include "support/test_meshes.hpp"
#include "clumpkit/shape/mesh_io.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>

using namespace clumpkit;
using test::read_json;
using test::run_clumpkit;

namespace {
const auto q = test::shell_quote;
const std::string sesame = test::source_path("meshes/sesame.stl");
const std::string quick = " --volume-samples 15000 --surface-samples 1500 -q";
}  // namespace

TEST(CliFit, SesameClumpFileAndInfo) {
  const auto dir = test::scratch_dir();
  auto r = run_clumpkit("fit " + sesame + " -n 9 -o " + q(dir / "s9.json") + " --mass 2.70mg --density 603" + quick);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("precision"), std::string::npos);
  EXPECT_NE(r.out.find("inconsistent input"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "s9.svg"));
  const auto j = read_json(dir / "s9.json");
  EXPECT_EQ(j["format"], "clumpkit-clump");
  EXPECT_EQ(j["spheres"].size(), 9u);
  for (const char* key : {"body_from_mesh", "mass_properties", "sum_of_spheres", "metrics", "effective_density",
                          "source_mesh", "fit", "time_step"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"precision", "dice", "iou", "volume_ratio", "inside_fraction", "coverage", "inertia_ratio",
                          "inertia_ratio_mass_matched", "com_offset", "surface_deviation_rms", "surface_deviation_max",
                          "min_radius"})
    EXPECT_TRUE(j["metrics"].contains(key)) << key;
  EXPECT_NEAR(j["mass_properties"]["mass"].get<double>(), 2.70e-6, 1e-12);
  EXPECT_GT(j["mass_properties"]["relative_error_bound"].get<double>(), 0);
  EXPECT_LT(j["mass_properties"]["relative_error_bound"].get<double>(), 1e-4);
  EXPECT_LT(j["mass_properties"]["volume"].get<double>(), j["sum_of_spheres"]["volume"].get<double>());

  r = run_clumpkit("info " + q(dir / "s9.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("clump: 9 spheres"), std::string::npos) << r.out;
  r = run_clumpkit("info " + q(dir / "s9.json") + " --against " + sesame + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto k = nlohmann::json::parse(r.out);
  EXPECT_NEAR(k["metrics"]["precision"].get<double>(), j["metrics"]["precision"].get<double>(), 1e-9);
}

TEST(CliFit, SameSeedSameFile) {
  const auto dir = test::scratch_dir();
  for (const char* name : {"a.json", "b.json"})
    ASSERT_EQ(run_clumpkit("fit " + sesame + " -n 5 --no-preview -o " + q(dir / name) + quick).status, 0);
  auto a = read_json(dir / "a.json"), b = read_json(dir / "b.json");
  // Only the wall times may differ.
  for (auto* j : {&a, &b}) {
    (*j)["fit"]["history"].erase("seconds");
    for (auto& s : (*j)["fit"]["history"]["stages"]) s.erase("seconds");
  }
  EXPECT_EQ(a, b);
}

TEST(CliFit, AutoCountReachesTheTarget) {
  const auto dir = test::scratch_dir();
  const auto r = run_clumpkit("fit " + sesame + " -n auto --target-precision 0.7 --no-preview -o " +
                              q(dir / "auto.json") + quick);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = read_json(dir / "auto.json");
  EXPECT_GE(j["metrics"]["precision"].get<double>(), 0.7);
  EXPECT_LE(j["spheres"].size(), 15u);
  // The ladder it climbed, as a table: every count tried once, the chosen one marked.
  const std::string csv = test::read_text(dir / "auto-ladder.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "spheres,precision,inertia_error,time_step_s,fit_seconds,note");
  EXPECT_NE(csv.find(std::to_string(j["spheres"].size()) + ","), std::string::npos) << csv;
  EXPECT_NE(csv.find(",chosen"), std::string::npos) << csv;
  EXPECT_TRUE(std::filesystem::exists(dir / "auto-ladder.svg"));
}

TEST(CliFit, AutoCountStopsAtTheCapAndWritesTheBestFit) {
  // An unreachable target with a small cap: the climb ends at the cap, says so, and keeps the best.
  const auto dir = test::scratch_dir();
  const auto r = run_clumpkit("fit " + sesame + " -n auto --target-precision 0.99 --max-spheres 5 --no-preview -o " +
                              q(dir / "auto.json") + quick);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("not reached"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("largest count allowed (5)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--max-spheres"), std::string::npos) << r.err;
  const auto j = read_json(dir / "auto.json");
  EXPECT_LE(j["spheres"].size(), 5u);
  const std::string csv = test::read_text(dir / "auto-ladder.csv");
  for (const char* n : {"\n1,", "\n2,", "\n3,", "\n4,", "\n5,"}) EXPECT_NE(csv.find(n), std::string::npos) << n << csv;
  EXPECT_EQ(csv.find("\n6,"), std::string::npos) << csv;
}

TEST(CliFit, AListOfCountsWritesEachClumpAndTheTable) {
  const auto dir = test::scratch_dir();
  const auto r = run_clumpkit("fit " + sesame + " -n 3,6 -o " + q(dir / "s.json") + quick);
  ASSERT_EQ(r.status, 0) << r.err;
  for (int n : {3, 6}) {
    const auto j = read_json(dir / ("s-" + std::to_string(n) + ".json"));
    EXPECT_EQ(j["spheres"].size(), static_cast<std::size_t>(n));
    EXPECT_EQ(j["fit"]["settings"]["n"], std::to_string(n));
    EXPECT_TRUE(std::filesystem::exists(dir / ("s-" + std::to_string(n) + ".svg")));
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "s.json"));
  const std::string csv = test::read_text(dir / "s-ladder.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3) << csv;
  EXPECT_NE(r.out.find("inertia error"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "s-ladder.svg"));
}

TEST(CliFit, BadRequests) {
  const auto dir = test::scratch_dir();
  shape::Mesh open = test::box(1, 1, 1);
  open.faces.pop_back();
  shape::save_mesh(open, dir / "open.stl");
  const std::pair<std::string, std::string> cases[] = {
      {"fit " + sesame + " -n 0 -o " + q(dir / "x.json"), "out of range"},
      {"fit " + sesame + " -n 5000 -o " + q(dir / "x.json"), "out of range"},
      {"fit " + sesame + " -n many -o " + q(dir / "x.json"), "not a sphere count"},
      {"fit " + sesame + " -n auto --target-precision 1.5 -o " + q(dir / "x.json"), "--target-precision"},
      {"fit " + sesame + " -n auto --max-spheres 0 -o " + q(dir / "x.json"), "--max-spheres"},
      {"fit " + sesame + " -n 9 --target-precision 0.8 -o " + q(dir / "x.json"), "belong to -n auto"},
      {"fit " + sesame + " -n 9,9 -o " + q(dir / "x.json"), "names 9 twice"},
      {"fit " + sesame + " -n 9,x -o " + q(dir / "x.json"), "not a sphere count"},
      {"fit " + sesame + " -n 5 --min-radius 0.9 -o " + q(dir / "x.json"), "more than half the mesh thickness"},
      {"fit " + q(dir / "open.stl") + " -n 5 -o " + q(dir / "x.json"), "not a closed solid"},
      {"fit " + sesame + " -n 5 -o /nonexistent-dir/x.json", "does not exist"},
      {"fit " + sesame + " -n 5 --mass 3furlongs -o " + q(dir / "x.json"), "unknown"},
  };
  for (const auto& [args, message] : cases) {
    SCOPED_TRACE(args);
    const auto r = run_clumpkit(args + " -q");
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "x.json"));
    EXPECT_FALSE(std::filesystem::exists(dir / "x.svg"));
  }
}

TEST(CliFit, InfoRefusesBadFiles) {
  const auto dir = test::scratch_dir();
  test::write_text(dir / "t.json", "{\"format\": \"clumpkit-clump\", \"version\": 1, \"sph");
  test::write_text(dir / "n.json", R"({"format": "clumpkit-clump", "version": 7, "spheres": [[0, 0, 0, 1]]})");
  auto r = run_clumpkit("info " + q(dir / "t.json"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("truncated"), std::string::npos) << r.err;
  r = run_clumpkit("info " + q(dir / "n.json"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("newer"), std::string::npos) << r.err;
}
