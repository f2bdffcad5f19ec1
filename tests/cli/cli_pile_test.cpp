// The real binary: `clumpkit fit` then `clumpkit pile --preset quick`, the path a new user takes,
// on clumps fitted from the shipped sesame mesh with default options; and what a pile prints
// before and while it runs when its output goes to a log.
#include "support/run_command.hpp"
#include "support/test_meshes.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <tuple>

using namespace clumpkit;
using test::run_clumpkit;

namespace {
const auto q = test::shell_quote;

class FittedSesameOnQuick : public ::testing::TestWithParam<std::tuple<int, bool>> {};

TEST_P(FittedSesameOnQuick, PilesWithoutBlowingUpAndMeasuresBothSlopes) {
  const auto [n, with_mass] = GetParam();
  const auto dir = test::scratch_dir();
  auto r = run_clumpkit("fit " + test::source_path("meshes/sesame.stl") + " -n " + std::to_string(n) + (with_mass ? " --mass 2.70mg" : "") +
                        " -q -o " + q(dir / "clump.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  r = run_clumpkit("pile " + q(dir / "clump.json") + " --preset quick --threads 1 --no-frames -o " + q(dir / "pile"));
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_EQ((r.out + r.err).find("blew up"), std::string::npos) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find("plan: about"), std::string::npos) << r.out << r.err;
  const auto j = test::read_json(dir / "pile" / "result.json");
  EXPECT_GT(j["particles"].get<int>(), 100);
  EXPECT_LT(j["max_overlap_over_radius"].get<double>(), 0.2) << "a seed was crushed: a contact overlapped a fifth of its sphere's radius";
  EXPECT_TRUE(j["came_to_rest"].get<bool>());
  EXPECT_TRUE(j["external_angle_deg"].is_number()) << j.dump();
  EXPECT_TRUE(std::filesystem::exists(dir / "pile" / "final.vtp"));
  // The pile's directory is what `repose` reads back: its final state, box and d_eq, the same angles.
  r = run_clumpkit("repose " + q(dir / "pile") + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto k = nlohmann::json::parse(r.out);
  // final.vtp holds 9 significant digits a coordinate, and the slope fits amplify that rounding
  // (1.1e-6 degrees seen on one fitted clump): the angles agree to 1e-4 degrees, four orders of
  // magnitude below a read-out's standard error (about 1 degree).
  for (const char* key : {"external_angle_deg", "internal_angle_deg"}) {
    ASSERT_EQ(k[key].is_number(), j[key].is_number()) << key;  // an angle the pile had none of, repose has none of
    if (j[key].is_number()) {
      EXPECT_NEAR(k[key].get<double>(), j[key].get<double>(), 1e-4) << key;
    }
  }
  EXPECT_EQ(k["box_mm"], j["box_mm"]);
}

TEST(CliRepose, ReadsThePilesOwnBoxAndRefusesAStateThatIsNotAPileOfTheBoxItMeasures) {
  const auto dir = test::scratch_dir();
  const std::string paper9 = test::source_path("examples/paper9.json");
  auto r = run_clumpkit("pile " + paper9 + " --preset quick --threads 1 -o " + q(dir / "pile"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = test::read_json(dir / "pile" / "result.json");
  // A frame inside the pile's directory: measured in the pile's box without options.
  std::filesystem::path last;
  for (const auto& e : std::filesystem::directory_iterator(dir / "pile" / "frames"))
    if (e.path().filename().string().starts_with("frame_0") && e.path() > last) last = e.path();
  r = run_clumpkit("repose " + q(last) + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["box_mm"], j["box_mm"]);
  r = run_clumpkit("repose " + q(dir / "pile" / "final.vtp"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("the pile's own"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
  // The same state measured in the paper's box (a copy outside the pile's directory): refused, with the fix.
  std::filesystem::copy_file(dir / "pile" / "final.vtp", dir / "loose.vtp");
  r = run_clumpkit("repose " + q(dir / "loose.vtp"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("a smaller box's pile"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--preset"), std::string::npos) << r.err;
  // In a smaller box than its own: seeds outside it.
  r = run_clumpkit("repose " + q(dir / "loose.vtp") + " --preset quick --scale 0.1");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("seeds lie outside"), std::string::npos) << r.err;
  // The first frame: the seeds still in the insertion region, above the strike-off level.
  r = run_clumpkit("repose " + q(dir / "pile" / "frames" / "frame_00000.vtp"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("not a drained pile"), std::string::npos) << r.err;
  // A pour: seeds spread over the floor of the box, nothing on the plates.
  std::string pour = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n76\nITEM: BOX BOUNDS ff ff ff\n0 0.04\n0 0.0068\n0 0.04\n"
                     "ITEM: ATOMS id mol x y z radius\n";
  for (int k = 0; k < 76; ++k)
    pour += fmt::format("{} {} {} {} 0.0004 0.0004\n", k + 1, k + 1, 0.001 + 0.001 * (k / 2), k % 2 ? 0.0055 : 0.0013);
  test::write_text(dir / "pour.dump", pour);
  r = run_clumpkit("repose " + q(dir / "pour.dump") + " --preset quick");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("no seed rests on either plate"), std::string::npos) << r.err;
  // A directory that is no pile's.
  r = run_clumpkit("repose " + q(dir));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("not a pile's"), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(Sesame, FittedSesameOnQuick,
                         ::testing::Combine(::testing::Values(9, 15, 28), ::testing::Bool()),
                         [](const auto& info) {
                           return std::to_string(std::get<0>(info.param)) + (std::get<1>(info.param) ? "SpheresWithMass" : "Spheres");
                         });

TEST(CliPile, PrintsItsPlanAndCostAndStartsAnHourLongPileOnlyWhenTold) {
  const auto dir = test::scratch_dir();
  const std::string paper9 = test::source_path("examples/paper9.json");
  // The default is the study's box: minutes.
  auto r = run_clumpkit("pile " + paper9 + " --threads 1 --dry-run -o " + q(dir / "s"));
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find("(scale 0.4, preset study)"), std::string::npos) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find(" min on "), std::string::npos) << r.out << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "s" / "result.json"));
  // The laboratory's box: hours. In a log (no terminal to ask) it says so; --dry-run stops before the work.
  r = run_clumpkit("pile " + paper9 + " --preset paper --threads 2 --dry-run -o " + q(dir / "p") + " < /dev/null");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find(" h on 2 threads"), std::string::npos) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find("warning: this pile is estimated at about"), std::string::npos) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find("no terminal to ask"), std::string::npos) << r.out << r.err;
  r = run_clumpkit("pile " + paper9 + " --preset paper --yes --dry-run -o " + q(dir / "p") + " < /dev/null");
  EXPECT_EQ((r.out + r.err).find("warning: this pile is estimated"), std::string::npos) << r.out << r.err;
  // A knob the blow-up message names has its flag, checked as its config key.
  r = run_clumpkit("pile " + paper9 + " --time-step-fraction 2 --dry-run -o " + q(dir / "t"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE((r.out + r.err).find("time_step_fraction"), std::string::npos) << r.out << r.err;
  r = run_clumpkit("pile " + paper9 + " --shear-modulus 1e7 --time-step-fraction 0.15 --dry-run -o " + q(dir / "t"));
  ASSERT_EQ(r.status, 0) << r.out << r.err;
}

}  // namespace
