// The calibration's parts (issue 16): the designs against the textbook tables, the quadratic
// surface against known functions, and the whole loop with a stand-in for the piles.
#include "clumpkit/error.hpp"
#include "clumpkit/study/calibration.hpp"
#include "support/run_command.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

using namespace clumpkit;
using namespace clumpkit::study;

namespace {

std::multiset<std::vector<double>> as_set(const std::vector<std::vector<double>>& x) { return {x.begin(), x.end()}; }

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The default factors over a face-centred central composite with `centres` centre piles, the
// study preset, measured angles `internal` and `external`.
CalibrationSpec ccd_spec(int centres, double internal, double external) {
  CalibrationSpec spec;
  spec.design = {DesignKind::central_composite, 0, centres};
  spec.internal = {internal};
  spec.external = {external};
  spec.config = dem::study_piling_config();
  spec.dir = test::scratch_dir();
  return spec;
}

}  // namespace

// Box-Behnken, 3 factors (Montgomery, Table 11.9 / Box & Behnken 1960): the 12 edge midpoints of
// the cube and the centre.
TEST(Design, BoxBehnkenOfThreeFactorsIsTheTextbookTable) {
  DesignSpec d;
  d.centre_points = 3;
  const auto x = design_points(d, 3);
  const std::vector<std::vector<double>> table{
      {-1, -1, 0}, {1, -1, 0}, {-1, 1, 0}, {1, 1, 0}, {-1, 0, -1}, {1, 0, -1}, {-1, 0, 1}, {1, 0, 1},
      {0, -1, -1}, {0, 1, -1}, {0, -1, 1}, {0, 1, 1}, {0, 0, 0},   {0, 0, 0},  {0, 0, 0}};
  EXPECT_EQ(as_set(x), as_set(table));
  EXPECT_EQ(design_points(DesignSpec{DesignKind::box_behnken, 0, 0}, 4).size(), 24u);
  EXPECT_EQ(design_points(DesignSpec{DesignKind::box_behnken, 0, 0}, 5).size(), 40u);
  test::expect_error([] { design_points(DesignSpec{}, 2); }, "use --design ccd");
  test::expect_error([] { design_points(DesignSpec{}, 6); }, "3 to 5 factors");
}

// Face-centred central composite, 2 factors: the 3 x 3 grid (corners, face centres, centre).
TEST(Design, CentralCompositeOfTwoFactorsIsTheThreeLevelGrid) {
  DesignSpec d{DesignKind::central_composite, 0, 1};
  const auto x = design_points(d, 2);
  std::vector<std::vector<double>> grid;
  for (double a : {-1.0, 0.0, 1.0})
    for (double b : {-1.0, 0.0, 1.0}) grid.push_back({a, b});
  EXPECT_EQ(as_set(x), as_set(grid));
  d.centre_points = 3;
  const auto three = design_points(d, 3);
  EXPECT_EQ(three.size(), 8u + 6u + 3u);  // 2^3 corners, 6 face centres, 3 centres
  for (const auto& p : three)
    EXPECT_TRUE(std::all_of(p.begin(), p.end(), [](double u) { return u == -1 || u == 0 || u == 1; }));
}

TEST(Design, LatinHypercubeHasOnePointPerStratumOfEveryFactor) {
  const DesignSpec d = parse_design("lhs:12");
  const auto x = design_points(DesignSpec{d.kind, d.points, 0, 7}, 3);
  ASSERT_EQ(x.size(), 12u);
  for (int f = 0; f < 3; ++f) {
    std::set<int> strata;
    for (const auto& p : x) strata.insert(static_cast<int>(std::floor((p[f] + 1) / 2 * 12)));
    EXPECT_EQ(strata.size(), 12u) << "factor " << f;
  }
  EXPECT_EQ(design_points(DesignSpec{d.kind, d.points, 0, 7}, 3), x);  // the same seed, the same design
  test::expect_error([] { design_points(DesignSpec{DesignKind::latin_hypercube, 5, 0}, 3); }, "fewer than the 10 coefficients");
  test::expect_error([] { parse_design("lhs:"); }, "point count");
  test::expect_error([] { parse_design("taguchi"); }, "use bbd");
}

TEST(ResponseSurface, RecoversAKnownQuadraticExactly) {
  const auto x = design_points(DesignSpec{DesignKind::central_composite, 0, 3}, 2);
  const auto f = [](const std::vector<double>& u) {
    return 40 + 3 * u[0] - 2 * u[1] + 1.5 * u[0] * u[0] - 0.5 * u[1] * u[1] + 0.75 * u[0] * u[1];
  };
  std::vector<double> y;
  for (const auto& u : x) y.push_back(f(u));
  const QuadraticSurface s = fit_quadratic(x, y, "test");
  const std::vector<double> expected{40, 3, -2, 1.5, -0.5, 0.75};
  for (int t = 0; t < 6; ++t) EXPECT_NEAR(s.coefficients[t], expected[t], 1e-12) << t;
  EXPECT_NEAR(s.r2, 1, 1e-12);
  for (const std::vector<double>& u : {std::vector{0.3, -0.7}, std::vector{-1.0, 1.0}}) {
    EXPECT_NEAR(s.predict(u), f(u), 1e-12);
    const auto g = s.gradient(u);
    EXPECT_NEAR(g[0], 3 + 3 * u[0] + 0.75 * u[1], 1e-12);
    EXPECT_NEAR(g[1], -2 - u[1] + 0.75 * u[0], 1e-12);
  }
  EXPECT_EQ(quadratic_term_names({"a", "b"}), (std::vector<std::string>{"1", "a", "b", "a^2", "b^2", "a*b"}));
}

// With noise of known sd on a quadratic, the residual sd estimates it, the coefficients' 95 %
// intervals hold the true values about 95 % of the time, and the lack-of-fit test stays quiet;
// on a term a quadratic lacks it speaks (u1^2 u2^2: a three-level design cannot see u^3, which
// equals u on its levels).
TEST(ResponseSurface, NoiseGivesTheRightErrorsAndLackOfFitFindsWhatAQuadraticLacks) {
  DesignSpec d{DesignKind::central_composite, 0, 4};
  const auto x = design_points(d, 2);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0, 0.5);
  int covered = 0, trials = 400, spoke = 0;
  double sd_sum = 0;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> y;
    for (const auto& u : x) y.push_back(10 + u[0] - 2 * u[1] * u[1] + noise(rng));
    const QuadraticSurface s = fit_quadratic(x, y, "noisy");
    sd_sum += s.residual_sd;
    // 95 % interval of b_1 (true 1) with t(0.975, n - p) for n = 13, p = 6.
    covered += std::abs(s.coefficients[1] - 1) <= student_t_quantile(0.975, s.runs - 6) * s.standard_errors[1];
    spoke += s.lack_of_fit_p < 0.05;
  }
  EXPECT_NEAR(sd_sum / trials, 0.5, 0.05);
  EXPECT_NEAR(covered / double(trials), 0.95, 0.03);
  EXPECT_LT(spoke / double(trials), 0.10);  // about 5 % false alarms
  std::vector<double> y;
  std::normal_distribution<double> small(0, 0.01);
  for (const auto& u : x) y.push_back(10 + 4 * u[0] * u[0] * u[1] * u[1] + small(rng));
  const QuadraticSurface quartic = fit_quadratic(x, y, "quartic");
  EXPECT_LT(quartic.lack_of_fit_p, 0.01);
  test::expect_error([&] { fit_quadratic({{0, 0}, {1, 1}}, {1, 2}, "tiny"); }, "tiny surface has 6 coefficients");
}

// The loop with a stand-in for the piles: angles that are a known function of the two default
// factors plus noise; the optimum found is where that function meets the measured values.
TEST(Calibration, FindsTheKnownOptimumOfAStandIn) {
  const CalibrationSpec spec = ccd_spec(3, 41.1, 46.8);
  const auto dir = spec.dir;
  // internal = 25.1 + 20 mu + 100 mu_r, external = 28.6 + 10 mu + 220 mu_r: 41.1 / 46.8 at
  // mu = 0.5, mu_r = 0.06 (inside the default box 0.34-0.67 x 0.01-0.09).
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0, 0.3);
  int piles = 0;
  const PileRunner stand_in = [&](const std::vector<PileJob>& jobs) {
    std::vector<dem::ReposeResult> out;
    for (const auto& j : jobs) {
      const double mu = j.config.seed_seed.friction, mr = j.config.seed_seed.rolling_friction;
      dem::ReposeResult r;
      r.internal.left.angle_deg = r.internal.right.angle_deg = 25.1 + 20 * mu + 100 * mr + noise(rng);
      r.external.left.angle_deg = r.external.right.angle_deg = 28.6 + 10 * mu + 220 * mr + noise(rng);
      r.bulk_density = 600;
      r.particles = 100;
      out.push_back(r);
      ++piles;
    }
    return out;
  };
  const shape::Clump clump = test::asymmetric_clump().clump;
  const CalibrationResult r = run_calibration(spec, clump, stand_in);
  EXPECT_EQ(piles, 9 + 2 + 3);  // the 3 x 3 grid with 3 centres, and 3 confirmations
  ASSERT_EQ(r.optimum.size(), 2u);
  EXPECT_NEAR(r.optimum[0], 0.5, 0.04);
  EXPECT_NEAR(r.optimum[1], 0.06, 0.004);
  EXPECT_TRUE(r.reachable);
  EXPECT_TRUE(r.confirmed) << r.verdict;
  EXPECT_GT(r.responses[0].surface.r2, 0.95);
  EXPECT_NEAR(r.calibrated.seed_seed.friction, r.optimum[0], 1e-12);
  EXPECT_EQ(r.calibrated.scale, spec.config.scale);  // everything not a factor is the base's
  write_calibration_report(spec, r);
  const dem::PilingConfig back = dem::load_piling_config(dir / "calibrated.toml");
  EXPECT_EQ(dem::piling_fingerprint(back, clump), dem::piling_fingerprint(r.calibrated, clump));
  EXPECT_NE(slurp(dir / "calibration.md").find("Calibrated: seed_seed.friction"), std::string::npos);
  EXPECT_NE(slurp(dir / "calibration.json").find("\"optimum\""), std::string::npos);
  // The pictures: each angle's contours with the measured level drawn (the box reaches it), and
  // every design run against its prediction.
  for (const char* file : {"contour_internal.svg", "contour_external.svg"}) {
    const std::string svg = slurp(dir / file);
    EXPECT_NE(svg.find("stroke=\"black\" stroke-width=\"2.5\""), std::string::npos) << file;
    EXPECT_NE(svg.find("black line: the measured"), std::string::npos) << file;
    EXPECT_NE(slurp(dir / "calibration.md").find(std::string("](") + file + ")"), std::string::npos);
  }
  const std::string pvs = slurp(dir / "predicted_vs_simulated.svg");
  std::size_t circles = 0;
  for (auto at = pvs.find("<circle"); at != std::string::npos; at = pvs.find("<circle", at + 1)) ++circles;
  EXPECT_EQ(circles, 2 * r.runs.size());  // two panels, every run in each
}

// A design run whose pile has no internal angle (a side with no slope) is left out of that
// surface and shown as "none" in the report's design table, never as "nan".
TEST(Calibration, ARunWithoutAnAngleIsLeftOutAndReportedAsNone) {
  const CalibrationSpec spec = ccd_spec(3, 41.1, 46.8);
  int run = 0;
  const PileRunner stand_in = [&](const std::vector<PileJob>& jobs) {
    std::vector<dem::ReposeResult> out;
    for (const auto& j : jobs) {
      const double mu = j.config.seed_seed.friction, mr = j.config.seed_seed.rolling_friction;
      dem::ReposeResult r;
      r.internal.left.angle_deg = r.internal.right.angle_deg = run++ == 1 ? NAN : 25.1 + 20 * mu + 100 * mr + 0.1 * (run % 3);
      r.external.left.angle_deg = r.external.right.angle_deg = 28.6 + 10 * mu + 220 * mr + 0.1 * (run % 2);
      r.bulk_density = 600;
      out.push_back(r);
    }
    return out;
  };
  const CalibrationResult r = run_calibration(spec, test::asymmetric_clump().clump, stand_in);
  EXPECT_TRUE(std::isnan(r.runs[1].internal()));
  EXPECT_EQ(r.responses[0].surface.runs, static_cast<int>(r.runs.size()) - 1);
  write_calibration_report(spec, r);
  const std::string md = slurp(spec.dir / "calibration.md");
  EXPECT_NE(md.find("| none |"), std::string::npos) << md;
  EXPECT_EQ(md.find("nan"), std::string::npos) << md;
}

// Measured values the box cannot reach: the verdict says so and names the factor held by its
// range, with the direction that would help.
TEST(Calibration, SaysWhenTheBoxCannotReachTheMeasuredValues) {
  const CalibrationSpec spec = ccd_spec(2, 60, 60);
  const PileRunner stand_in = [&](const std::vector<PileJob>& jobs) {
    std::vector<dem::ReposeResult> out;
    for (const auto& j : jobs) {
      dem::ReposeResult r;
      const double a = 30 + 100 * j.config.seed_seed.rolling_friction + 5 * j.config.seed_seed.friction;
      r.internal.left.angle_deg = r.internal.right.angle_deg = a + 0.1 * (j.config.seed % 3);
      r.external.left.angle_deg = r.external.right.angle_deg = a + 1 + 0.1 * (j.config.seed % 2);
      out.push_back(r);
    }
    return out;
  };
  const CalibrationResult r = run_calibration(spec, test::asymmetric_clump().clump, stand_in);
  EXPECT_FALSE(r.reachable);
  EXPECT_FALSE(r.confirmed);
  EXPECT_NE(r.verdict.find("No point in the factor box"), std::string::npos) << r.verdict;
  EXPECT_NE(r.verdict.find("seed_seed.rolling_friction at its high end 0.09: a higher value"), std::string::npos) << r.verdict;
  EXPECT_EQ(r.verdict.find("explains little"), std::string::npos) << r.verdict;  // these surfaces explain the runs
  // Each angle's reach over the box: 30 + 100 mu_r + 5 mu (+ at most 0.2 of the seeds' offsets)
  // is highest at the (0.67, 0.09) corner, 42.35, and lowest at (0.34, 0.01), 32.7.
  for (const Response& resp : r.responses) {
    const double offset = resp.name == "internal angle" ? 0.1 : 1.05;
    EXPECT_NEAR(resp.high, 42.35 + offset, 0.15) << resp.name;
    EXPECT_NEAR(resp.low, 32.7 + offset, 0.15) << resp.name;
    EXPECT_EQ(resp.high_at, (std::vector<double>{1, 1})) << resp.name;
    EXPECT_EQ(resp.low_at, (std::vector<double>{-1, -1})) << resp.name;
  }
  EXPECT_NE(r.verdict.find("The internal angle surface spans 32."), std::string::npos) << r.verdict;
  EXPECT_NE(r.verdict.find("the surface would go on rising with seed_seed.friction above 0.67 and seed_seed.rolling_friction above "
                           "0.09"),
            std::string::npos)
      << r.verdict;
  write_calibration_report(spec, r);  // the contour map says that 60° is nowhere in the box
  EXPECT_NE(slurp(spec.dir / "contour_internal.svg").find("the measured 60.0 ° is outside"), std::string::npos);
  EXPECT_EQ(slurp(spec.dir / "contour_internal.svg").find("stroke-width=\"2.5\""), std::string::npos);
}

// An external angle whose surface peaks inside the box, below the measured value: no range
// holds it there, and the verdict says that no widening of these factors brings it.
TEST(Calibration, SaysWhenNoFactorsRangeHoldsAResponseBack) {
  const CalibrationSpec spec = ccd_spec(2, 40, 50);
  const PileRunner stand_in = [&](const std::vector<PileJob>& jobs) {
    std::vector<dem::ReposeResult> out;
    for (const auto& j : jobs) {
      const double u = (j.config.seed_seed.friction - 0.505) / 0.165, v = (j.config.seed_seed.rolling_friction - 0.05) / 0.04;
      dem::ReposeResult r;
      r.internal.left.angle_deg = r.internal.right.angle_deg = 40 + 3 * u + 0.1 * (j.config.seed % 3);
      r.external.left.angle_deg = r.external.right.angle_deg = 30 - 4 * u * u - 3 * v * v + 0.1 * (j.config.seed % 2);
      out.push_back(r);
    }
    return out;
  };
  const CalibrationResult r = run_calibration(spec, test::asymmetric_clump().clump, stand_in);
  EXPECT_FALSE(r.reachable);
  const Response& external = r.responses[1];
  EXPECT_NEAR(external.high, 30.05, 0.15);
  EXPECT_NEAR(external.high_at[0], 0, 0.05);
  EXPECT_NEAR(external.high_at[1], 0, 0.05);
  EXPECT_NE(r.verdict.find("The external angle surface spans"), std::string::npos) << r.verdict;
  EXPECT_NE(r.verdict.find("no factor's range holds it there"), std::string::npos) << r.verdict;
  EXPECT_EQ(r.verdict.find("The internal angle surface spans"), std::string::npos) << r.verdict;  // 40 is inside its reach
}

// Angles that do not depend on the factors at all (scatter only): the verdict says that the
// surfaces cannot place an optimum.
TEST(Calibration, SaysWhenTheSurfacesAreOnlyNoise) {
  const CalibrationSpec spec = ccd_spec(3, 41.1, 46.8);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> scatter(35, 4);
  const PileRunner noise = [&](const std::vector<PileJob>& jobs) {
    std::vector<dem::ReposeResult> out(jobs.size());
    for (auto& r : out) {
      r.internal.left.angle_deg = r.internal.right.angle_deg = scatter(rng);
      r.external.left.angle_deg = r.external.right.angle_deg = scatter(rng) - 7;
    }
    return out;
  };
  const CalibrationResult r = run_calibration(spec, test::asymmetric_clump().clump, noise);
  EXPECT_LT(r.responses[0].surface.adjusted_r2, 0.5);
  EXPECT_NE(r.verdict.find("internal angle surface explains little"), std::string::npos) << r.verdict;
}

TEST(Calibration, BadFactorsAndMeasurementsFailBeforeAnyPile) {
  const dem::PilingConfig base = dem::study_piling_config();
  EXPECT_EQ(parse_factor("seed_glass.friction=0.3:0.5", base).hi, 0.5);
  test::expect_error([&] { parse_factor("seed_seed.fricton=0.2:0.5", base); }, "seed_seed.fricton: unknown key");
  test::expect_error([&] { parse_factor("seed_seed.friction=0.5:0.2", base); }, "low end must be below");
  test::expect_error([&] { parse_factor("seed_seed.rolling_friction=0.01:3", base); }, "out of range");
  test::expect_error([&] { parse_factor("friction=0.2:0.5", base); }, "SECTION.KEY");
  test::expect_error([&] { parse_factor("seed_seed.friction", base); }, "KEY=LO:HI");
  CalibrationSpec spec;
  spec.config = base;
  spec.internal = {41.1};
  spec.external = {146.8};
  int piles = 0;
  const PileRunner count = [&](const std::vector<PileJob>& jobs) {
    piles += static_cast<int>(jobs.size());
    return std::vector<dem::ReposeResult>(jobs.size());
  };
  const shape::Clump clump = test::asymmetric_clump().clump;
  test::expect_error([&] { run_calibration(spec, clump, count); }, "the measured external angle must be an angle");
  spec.external = {46.8};
  test::expect_error([&] { run_calibration(spec, clump, count); }, "use --design ccd");  // BBD, two factors
  spec.design = {DesignKind::latin_hypercube, 3, 0};
  test::expect_error([&] { run_calibration(spec, clump, count); }, "fewer than the 6 coefficients");
  spec.design = {DesignKind::central_composite, 0, 1};
  spec.factors = {{"seed_seed.friction", 0.3, 0.5}, {"seed_seed.friction", 0.4, 0.6}};
  test::expect_error([&] { run_calibration(spec, clump, count); }, "given twice");
  EXPECT_EQ(piles, 0);
}

// Piles handed to another machine come back pending: the design's stop the calibration before any
// fit, the confirmation's before any verdict; the result names the decks still to run.
TEST(Calibration, StopsAtDecksThatHaveNotRunAndNamesThem) {
  const CalibrationSpec spec = ccd_spec(3, 41.1, 46.8);
  bool design_ran = false;
  const auto answer = [&](const std::vector<PileJob>& jobs, bool pending) {
    std::vector<dem::ReposeResult> out;
    for (const auto& j : jobs) {
      dem::ReposeResult r;
      r.pending = pending;
      const double mu = j.config.seed_seed.friction, mr = j.config.seed_seed.rolling_friction;
      r.internal.left.angle_deg = r.internal.right.angle_deg = 25.1 + 20 * mu + 100 * mr + 0.1 * (j.config.seed % 3);
      r.external.left.angle_deg = r.external.right.angle_deg = 28.6 + 10 * mu + 220 * mr - 0.1 * (j.config.seed % 3);
      r.bulk_density = 600, r.particles = 100;
      out.push_back(r);
    }
    return out;
  };
  const shape::Clump clump = test::asymmetric_clump().clump;
  // Nothing has run: the design's decks are pending, nothing is fitted.
  CalibrationResult r = run_calibration(spec, clump, [&](const std::vector<PileJob>& jobs) { return answer(jobs, true); });
  ASSERT_EQ(r.pending.size(), 11u);  // the 3 x 3 grid and 2 more centre piles
  EXPECT_EQ(r.pending[0], spec.dir / "design" / "run01" / "liggghts");
  EXPECT_TRUE(r.responses.empty());
  EXPECT_TRUE(r.verdict.empty());
  // The design has run, the confirmation's decks not yet: the optimum is found, not confirmed.
  r = run_calibration(spec, clump, [&](const std::vector<PileJob>& jobs) {
    const bool confirmation = design_ran;
    design_ran = true;
    return answer(jobs, confirmation);
  });
  ASSERT_EQ(r.pending.size(), 3u);
  EXPECT_EQ(r.pending[0], spec.dir / "confirm" / "pile1" / "liggghts");
  EXPECT_EQ(r.responses.size(), 2u);
  EXPECT_NEAR(r.optimum[0], 0.5, 0.05);
  EXPECT_FALSE(r.confirmed);
  EXPECT_TRUE(r.verdict.empty());
}
