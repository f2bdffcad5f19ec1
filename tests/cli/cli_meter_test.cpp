// The real binary: `clumpkit compare` on files and on the paper's published summary, its bad
// input; `clumpkit meter --write-geometry` (walls that assimp reads back, a config that reads
// back, the shipped examples/seed-meter the same), and a tiny clearance sweep with its report, reused on a second run.
#include "clumpkit/dem/meter/seed_meter.hpp"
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

TEST(CliCompare, FilesAndSummariesGiveTheTestsAndBadInputIsNamed) {
  const auto dir = test::scratch_dir();
  test::write_text(dir / "sim.csv", "oscillation,count\n1,4\n2,3\n3,4\n4,5\n5,3\n6,4\n7,4\n8,3\n9,5\n10,4\n");
  test::write_text(dir / "lab.txt", "4\n5\n3\n4\n4\n6\n3\n4\n5\n4\n");
  auto r = run_clumpkit("compare " + q(dir / "sim.csv") + " " + q(dir / "lab.txt") + " --bins 4 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["mean"][0].get<double>(), 3.9);
  EXPECT_DOUBLE_EQ(j["mean"][1].get<double>(), 4.2);
  EXPECT_EQ(j["n"][0], 10);
  EXPECT_EQ(j["dof_chi2"], 1);
  EXPECT_TRUE(j["chi2"][0].is_number());
  EXPECT_TRUE(j["means_equal"].get<bool>());
  // The paper's published summary, its S^2 read as standard deviations: t 0.7289 comes back.
  r = run_clumpkit("compare 3.722:0.14699556:20 3.831:0.30096196:20");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("t = -0.728"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("needs the values"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the means are statistically equal"), std::string::npos) << r.out;
  for (const auto& [args, says] : std::vector<std::pair<std::string, std::string>>{
           {q(dir / "sim.csv") + " nothing.csv", "neither a file nor a summary"},
           {q(dir / "sim.csv") + " " + q(dir / "lab.txt") + " --alpha 0.9", "significance level alpha 0.9"},
           {q(dir / "sim.csv") + " 3:0:10", "variance"}}) {
    r = run_clumpkit("compare " + args);
    EXPECT_EQ(r.status, 1) << args;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
  }
}

TEST(CliMeter, WritesItsGeometryAndSweepsTheClearanceWithReuse) {
  const auto dir = test::scratch_dir();
  auto r = run_clumpkit("meter --write-geometry " + q(dir / "geo") + " --clearance 5");
  ASSERT_EQ(r.status, 0) << r.err;
  const shape::Mesh plate = shape::load_mesh(dir / "geo" / "plate.stl");
  EXPECT_EQ(plate.faces.size(), 12u);
  const shape::Mesh front = shape::load_mesh(dir / "geo" / "front_wall.stl");
  EXPECT_EQ(front.faces.size(), 8u);  // the strip above the holes and three pillars
  const dem::MeterConfig back = dem::load_meter_config(dir / "geo" / "meter.toml");
  EXPECT_DOUBLE_EQ(back.clearance, 0.005);
  // The device shipped in examples/seed-meter is the one the default config builds.
  r = run_clumpkit("meter --write-geometry " + q(dir / "default"));
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"plate.stl", "front_wall.stl", "meter.toml"})
    EXPECT_EQ(test::read_text(dir / "default" / f), test::read_text(test::source_path(std::string("examples/seed-meter/") + f)))
        << f << " in examples/seed-meter is not what `clumpkit meter --write-geometry` writes now: write it again";
  const std::string clump = test::source_path("examples/sesame9.json");
  const std::string sweep = "meter " + clump + " --seeds 120 --oscillations 2 --sweep clearance=8,13 --jobs 2 -o " + q(dir / "sweep");
  r = run_clumpkit(sweep);
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("clearance 13 mm: flow"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(test::read_text(dir / "sweep" / "campaign.json"));
  ASSERT_EQ(j["points"].size(), 2u);
  EXPECT_EQ(j["points"][1]["values"][0], 13);
  EXPECT_EQ(j["points"][0]["counts"].size(), 2u);  // two oscillations, one run
  EXPECT_NE(test::read_text(dir / "sweep" / "sweep.md").find("no confidence intervals"), std::string::npos);
  EXPECT_NE(test::read_text(dir / "sweep" / "flow.svg").find("paper (EDEM)"), std::string::npos);
  const auto counts = test::read_text(dir / "sweep" / "point01" / "run1" / "counts.csv");
  EXPECT_EQ(counts.substr(0, 24), "oscillation,count,mass_g");
  r = run_clumpkit(sweep);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("(finished before: reused)"), std::string::npos) << r.out;
  r = run_clumpkit("meter " + clump + " --sweep clearance=-30:30:5 -o " + q(dir / "bad"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("never open"), std::string::npos) << r.err;
  r = run_clumpkit("meter " + clump + " --engine warp -o " + q(dir / "bad-engine"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--engine"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "bad-engine"));
  r = run_clumpkit("meter " + clump + " --engine liggghts --np 0 -o " + q(dir / "bad"));
  EXPECT_EQ(r.status, 2);  // a usage error: --np has its range
  EXPECT_NE(r.err.find("--np: Value 0 not in range 1 to 4096"), std::string::npos) << r.err;
}
