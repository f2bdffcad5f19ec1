#pragma once
// Calibration of contact parameters against measured angles of repose (issue 16), as DEM users
// do it by hand: a designed experiment over a box of factors (piling-config keys), one pile per
// design point (the centre repeated with other insertion seeds, for the pure error), a
// quadratic response surface per response, the point of the box whose predicted responses are
// nearest the measured ones, and confirmation piles there with their 95 % CIs.
#include "clumpkit/dem/piling/piling.hpp"
#include "clumpkit/shape/clump.hpp"
#include "clumpkit/study/design.hpp"
#include "clumpkit/study/pile_jobs.hpp"
#include "clumpkit/study/response_surface.hpp"
#include "clumpkit/study/statistics.hpp"

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace clumpkit::study {

// Seed-seed friction and rolling friction over the ranges of dem-force-laws.md (section 3).
std::vector<Factor> default_calibration_factors();
// "seed_seed.friction=0.34:0.67"; the key and both ends checked as the config reader checks them.
Factor parse_factor(const std::string& text, const dem::PilingConfig& base);

struct CalibrationSpec {
  std::vector<Factor> factors;  // empty: default_calibration_factors()
  DesignSpec design;            // its kind: Box-Behnken needs 3-5 factors (the CLI picks ccd for fewer)
  Measured internal, external;  // degrees
  Measured bulk;                // kg/m^3; mean NaN: the bulk density is not a response
  double tolerance = 2;         // degrees: the confirmation's angles within this of the measured
  double bulk_tolerance = 0.02; // relative, for the bulk density
  int confirmations = 3;        // piles at the optimum, insertion seeds not used by the design
  dem::PilingConfig config;     // the base: every key not a factor
  PileJobOptions piles;         // engine, processes, jobs
  std::filesystem::path dir;    // design/runNN, confirm/pileK, the report
};

// What one batch of piles returns; the default runs them (run_pile_jobs). A stand-in (tests)
// computes the responses from the configs.
using PileRunner = std::function<std::vector<dem::ReposeResult>(const std::vector<PileJob>&)>;

struct CalibrationRun {
  std::vector<double> coded, natural;
  dem::ReposeResult pile;
  double internal() const { return pile.failed ? NAN : pile.internal.mean_deg(); }
  double external() const { return pile.failed ? NAN : pile.external.mean_deg(); }
  double bulk() const { return pile.failed ? NAN : pile.bulk_density; }
};

struct Response {
  std::string name;      // "internal angle", "external angle", "bulk density"
  std::string unit;      // "°", "kg/m³"
  Measured measured;
  double weight = 1;     // 1 / the tolerance in the response's unit: the objective is sum (w (y - m))^2
  std::vector<double> simulated;  // per design run; NaN where its pile failed
  QuadraticSurface surface;
  double predicted = 0, predicted_se = 0;  // at the optimum
  double low = 0, high = 0;                // the least and greatest the surface predicts in the box
  std::vector<double> low_at, high_at;     // where (coded)
  Estimate confirmed;                      // the confirmation piles
  TTest vs_measured;
  bool within_tolerance = false;           // |confirmed mean - measured| <= tolerance
};

struct CalibrationResult {
  std::vector<Factor> factors;
  DesignSpec design;
  std::vector<CalibrationRun> runs;
  std::vector<Response> responses;
  std::vector<double> optimum_coded, optimum;  // in the factors' units
  double objective = 0;                        // sum (w (y_pred - m))^2 at the optimum
  bool reachable = false;                      // every predicted response within its tolerance at the optimum
  std::vector<std::string> at_bounds;          // factors held by their range, with the direction that would help
  std::vector<dem::ReposeResult> confirmations;
  bool confirmed = false;                      // every confirmed mean within its tolerance of the measured value
  dem::PilingConfig calibrated;                // the base with the optimum
  std::vector<std::string> failed;             // design runs and confirmations that failed, with the reason
  // LIGGGHTS decks handed to another machine (PileJobOptions::hand_off) and not yet run: the
  // design's (then nothing is fitted) or the confirmation's (then nothing is confirmed). The
  // result is then incomplete: no verdict, no report; run the decks and call again.
  std::vector<std::filesystem::path> pending;
  std::string verdict;
};

struct CalibrationProgress {
  std::string message;
};

// Checks everything before any pile runs (factors, ranges, the design's size, the measured
// values), runs the design, fits the surfaces, finds the optimum, runs the confirmations.
CalibrationResult run_calibration(const CalibrationSpec& spec, const shape::Clump& clump, const PileRunner& runner = {},
                                  const std::function<void(const CalibrationProgress&)>& progress = {});

// calibration.md (design table, surfaces, optimum, confirmation, verdict), calibration.json,
// calibrated.toml (a piling config that `clumpkit pile --config` takes as it is) in spec.dir.
void write_calibration_report(const CalibrationSpec& spec, const CalibrationResult& r);

}  // namespace clumpkit::study
