// The piling test end to end on a small box: a run that comes to rest with both angles, every
// seed accounted for, a resumed run identical to an uninterrupted one; and the bad input that
// must fail before any long work.
#include "clumpkit/dem/piling/piling.hpp"
#include "clumpkit/dem/liggghts/piling_liggghts.hpp"
#include "clumpkit/dem/piling/piling_readout.hpp"
#include "clumpkit/shape/clump_file.hpp"
#include "support/run_command.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>
#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>

using namespace clumpkit;
using namespace clumpkit::dem;

namespace {

shape::Clump sesame9() { return shape::read_clump_file(test::source_path("examples/sesame9.json")).clump; }

PilingConfig small_box() {
  PilingConfig c = quick_piling_config();
  c.scale = 0.15;
  return c;
}

struct Interrupted {};

}  // namespace

TEST(Piling, SmallBoxComesToRestWithBothAnglesAndResumesIdentically) {
  const PilingConfig c = small_box();
  const shape::Clump clump = sesame9();
  const auto root = test::scratch_dir();
  PilingControl whole;
  whole.dir = root / "whole";
  whole.frames = false;
  const ReposeResult r = run_piling(c, clump, whole);
  EXPECT_TRUE(r.came_to_rest);
  // Each side is a granular slope (not a wall, not a puddle), or has no angle and a note says why.
  std::size_t missing = 0;
  for (double a : {r.internal.left.angle_deg, r.internal.right.angle_deg, r.external.left.angle_deg, r.external.right.angle_deg}) {
    if (std::isfinite(a)) EXPECT_TRUE(a > 5 && a < 75) << a << "\n" << repose_json(r, c);
    else ++missing;
  }
  EXPECT_GE(r.notes.size(), missing) << repose_json(r, c);
  EXPECT_TRUE(std::isfinite(r.external.mean_deg())) << repose_json(r, c);
  EXPECT_GT(r.particles, 40);
  EXPECT_EQ(r.spheres, 9 * r.particles);  // every struck-fill seed is still in the box (no loss through walls)
  EXPECT_GT(r.solid_fraction, 0.3);
  EXPECT_LT(r.solid_fraction, 0.7);
  EXPECT_NEAR(r.bulk_density, r.solid_fraction * clump.density, 1e-9 * r.bulk_density);
  EXPECT_GT(r.simulated_seconds, r.open_time);

  // Interrupt after the panels opened, then resume from the last checkpoint: the same result.
  PilingControl part;
  part.dir = root / "resumed";
  part.frames = false;
  part.progress = [&](const PilingProgress& p) {
    if (p.phase == "drain" && p.time > r.open_time + 0.06) throw Interrupted{};
  };
  EXPECT_THROW(run_piling(c, clump, part), Interrupted);
  part.progress = {};
  part.resume = true;
  const ReposeResult again = run_piling(c, clump, part);
  // The same angles bit for bit, or no angle both times (NaN), side by side.
  const auto same = [](double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; };
  for (auto [x, y] : {std::pair{again.internal.left.angle_deg, r.internal.left.angle_deg},
                      std::pair{again.internal.right.angle_deg, r.internal.right.angle_deg},
                      std::pair{again.external.left.angle_deg, r.external.left.angle_deg},
                      std::pair{again.external.right.angle_deg, r.external.right.angle_deg}})
    EXPECT_TRUE(same(x, y)) << x << " vs " << y;
  EXPECT_EQ(again.bulk_density, r.bulk_density);
  EXPECT_EQ(again.simulated_seconds, r.simulated_seconds);
  EXPECT_EQ(again.particles, r.particles);
  const std::string json = repose_json(r, c);
  for (const char* key : {"internal_angle_deg", "external_angle_deg", "bulk_density", "particles", "spheres", "wall_seconds"})
    EXPECT_NE(json.find(std::string("\"") + key + "\""), std::string::npos) << key;
  EXPECT_NE(repose_svg(r, c).find("<svg"), std::string::npos);
}

// profile.svg draws what one sees through the front glass: a sphere wholly behind a nearer,
// larger one is left out, one that shows past its edge is drawn, behind the nearer one.
TEST(Piling, TheSideViewLeavesOutOnlySpheresWhollyHiddenBehindNearerOnes) {
  const PilingConfig c = quick_piling_config();
  ReposeResult r;
  r.final_spheres = {{0.010, 0.005, 0.005, 0.001},      // behind the front sphere, wholly within its outline
                     {0.0125, 0.006, 0.005, 0.001},     // behind it too, half of it out to the right: shows
                     {0.010, 0.0005, 0.005, 0.002},     // the front sphere
                     {0.030, 0.020, 0.004, 0.001}};     // far from the others: shows
  const std::string svg = repose_svg(r, c);
  std::vector<std::size_t> at;
  for (auto k = svg.find("<circle"); k != std::string::npos; k = svg.find("<circle", k + 1)) at.push_back(k);
  ASSERT_EQ(at.size(), 3u) << svg;
  const double px = 700 / c.L();
  const auto cx = [&](double x) { return fmt::format("cx=\"{:.1f}\"", 40 + x * px); };
  // Back to front: the far one (y 20 mm), the one peeking out (6 mm), the front one (0.5 mm).
  EXPECT_LT(svg.find(cx(0.030)), svg.find(cx(0.0125)));
  EXPECT_LT(svg.find(cx(0.0125)), svg.find(cx(0.010)));
}

TEST(Piling, BadBoxesAndConfigsFailBeforeAnyWork) {
  const shape::Clump clump = sesame9();
  PilingConfig c;
  c.scale = 0.05;
  test::expect_error([&] { plan_piling(c, clump); }, "too small for seeds");
  c.scale = 0.12;
  c.fill_height = 0.02;
  c.width = 0.05;
  test::expect_error([&] { plan_piling(c, clump); }, "raise the box scale");
  const auto dir = test::scratch_dir();
  test::write_text(dir / "unknown.toml", "[box]\nscale = 0.2\nlenght = 0.1\n");
  test::expect_error([&] { load_piling_config(dir / "unknown.toml"); }, "box.lenght: unknown key");
  test::write_text(dir / "model.toml", "[simulation]\nrolling_model = \"sticky\"\n");
  test::expect_error([&] { load_piling_config(dir / "model.toml"); }, "simulation.rolling_model");
  test::write_text(dir / "range.toml", "[seed_seed]\nfriction = -1\n");
  test::expect_error([&] { load_piling_config(dir / "range.toml"); }, "seed_seed.friction");
  test::write_text(dir / "plates.toml", "[box]\nplate_width = 0.1\n");
  test::expect_error([&] { load_piling_config(dir / "plates.toml"); }, "box.plate_width");
}

// The insertion region holds the seeds at simulation.insert_fraction: its height above the
// plates' reach is bodies * V / (fraction * L * W), so doubling the fraction halves it.
TEST(Piling, InsertionFractionSetsTheRegionHeight) {
  const shape::Clump clump = sesame9();
  PilingConfig c = study_piling_config();
  const PilingPlan sparse = plan_piling(c, clump);
  c.insert_fraction = 2 * PilingConfig{}.insert_fraction;
  const PilingPlan dense = plan_piling(c, clump);
  EXPECT_EQ(dense.bodies, sparse.bodies);
  const double column = sparse.bodies * clump.union_unit.volume / (PilingConfig{}.insert_fraction * c.L() * c.W());
  EXPECT_NEAR(sparse.insert_top - dense.insert_top, column / 2, 1e-12);
  EXPECT_LT(dense.expected_time, sparse.expected_time);
  const auto dir = test::scratch_dir();
  test::write_text(dir / "dense.toml", "[simulation]\ninsert_fraction = 0.18\n");
  EXPECT_EQ(load_piling_config(dir / "dense.toml").insert_fraction, 0.18);
  test::write_text(dir / "jam.toml", "[simulation]\ninsert_fraction = 0.5\n");
  test::expect_error([&] { load_piling_config(dir / "jam.toml"); }, "simulation.insert_fraction");
  EXPECT_NE(piling_fingerprint(load_piling_config(dir / "dense.toml"), clump), piling_fingerprint(PilingConfig{}, clump));
}

TEST(CliPile, RefusesBadInputWithClearErrors) {
  const auto dir = test::scratch_dir();
  test::write_text(dir / "not_a_clump.json", "{\"hello\": 1}\n");
  auto r = test::run_clumpkit("pile " + test::shell_quote(dir / "not_a_clump.json") + " -o " + test::shell_quote(dir / "out"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("not_a_clump.json"), std::string::npos) << r.err;
  r = test::run_clumpkit("pile " + test::source_path("examples/sesame9.json") + " --scale 0.05 -o " + test::shell_quote(dir / "o2"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("raise the box scale"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "o2" / "result.json"));
  r = test::run_clumpkit("study " + test::source_path("meshes/sesame.stl") + " --counts 9,x --measured-internal 41.1 "
                         "--measured-external 46.8 -o " + test::shell_quote(dir / "s"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--counts"), std::string::npos) << r.err;
}

// The LIGGGHTS deck's insertion follows the config's seed: repeats with other seeds are other
// piles (a deck with fixed LIGGGHTS seeds gave three identical "repeats").
TEST(PilingDeck, InsertionSeedsFollowTheConfigSeed) {
  const shape::Clump clump = shape::read_clump_file(test::source_path("examples/sesame9.json")).clump;
  const auto dir = test::scratch_dir();
  const auto deck_line = [&](std::uint64_t seed, const std::string& start) {
    PilingConfig c = quick_piling_config();
    c.seed = seed;
    LiggghtsOptions o;
    o.dir = dir / std::to_string(seed);
    write_piling_deck(c, clump, o);
    const std::string deck = test::read_text(o.dir / "in.piling");
    const auto at = deck.find(start);
    EXPECT_NE(at, std::string::npos) << start;
    return deck.substr(at, deck.find('\n', at) - at);
  };
  EXPECT_NE(deck_line(1, "fix ins all insert/pack seed"), deck_line(2, "fix ins all insert/pack seed"));
  EXPECT_NE(deck_line(2, "fix pdd1 all particledistribution/discrete"),
            deck_line(3, "fix pdd1 all particledistribution/discrete"));
  EXPECT_EQ(deck_line(7, "fix ins all insert/pack seed"), deck_line(7, "fix ins all insert/pack seed"));
  // LIGGGHTS wants primes above 10000.
  std::stringstream ss(deck_line(5, "fix ins all insert/pack seed").substr(29));
  long prime = 0;
  ss >> prime;
  EXPECT_GT(prime, 10000);
  for (long d = 2; d * d <= prime; ++d) EXPECT_NE(prime % d, 0) << prime << " is divisible by " << d;
}

TEST(Piling, TheDrainEndsWhenBothAnglesAreSteadyNotWhenTheyStopJittering) {
  const PilingConfig c = study_piling_config();  // window 0.1 s, 0.5°, fewer than 1 % moving
  using R = ReposeResult::DrainReadout;
  // Read-outs every 0.01 s: the internal angle steady, the external one jittering by ±0.9° about
  // 34.5° (a range of 1.8°, as single seeds roll over a large pile's flank). The means of the
  // window's halves agree: steady. A bound on the range (the rule before) never ended such a drain.
  std::vector<R> jitter;
  for (int k = 0; k <= 11; ++k) jitter.push_back({0.89 + 0.01 * k, 39.58, 34.5 + (k % 2 ? 0.9 : -0.9), 0.003});
  EXPECT_TRUE(readout_converged(c, jitter));
  // The last read-outs of a scale-0.6 pile of the study preset (t, internal, external, moving): its
  // external angle still fell, the halves' means 34.85° and 34.15°: not steady yet.
  const std::vector<R> pile06 = {{0.8886, 39.5896, 35.1944, 0.0053}, {0.8986, 39.5882, 35.5812, 0.0044},
                                 {0.9086, 39.5862, 34.4839, 0.0042}, {0.9186, 39.5859, 34.7586, 0.0042},
                                 {0.9286, 39.5850, 34.3625, 0.0034}, {0.9386, 39.5832, 35.1345, 0.0029},
                                 {0.9485, 39.5891, 34.8124, 0.0027}, {0.9585, 39.5875, 34.3346, 0.0030},
                                 {0.9685, 39.5805, 34.0442, 0.0019}, {0.9785, 39.5502, 34.3992, 0.0019},
                                 {0.9885, 39.5742, 33.7483, 0.0016}, {0.9985, 39.5079, 34.2116, 0.0015}};
  EXPECT_FALSE(readout_converged(c, pile06));
  // The jittering angle drifting by 2° over the window as well: not steady.
  std::vector<R> drifting = jitter;
  for (std::size_t k = 0; k < drifting.size(); ++k) drifting[k].external_deg += 2.0 * k / (drifting.size() - 1);
  EXPECT_FALSE(readout_converged(c, drifting));
  // Steady angles with 2 % of the seeds still moving: not yet.
  std::vector<R> moving = jitter;
  moving.back().moving_fraction = 0.02;
  EXPECT_FALSE(readout_converged(c, moving));
  // Fewer read-outs than the window: not yet; an angle missing at some read-outs: not steady.
  EXPECT_FALSE(readout_converged(c, {jitter.end() - 4, jitter.end()}));
  std::vector<R> gap = jitter;
  gap[6].internal_deg = NAN;
  EXPECT_FALSE(readout_converged(c, gap));
  // An angle absent at every read-out (a side with no slope) does not hold the drain.
  std::vector<R> none = jitter;
  for (auto& r : none) r.internal_deg = NAN;
  EXPECT_TRUE(readout_converged(c, none));
}
