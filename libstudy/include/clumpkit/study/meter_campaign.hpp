#pragma once
// Campaigns of seed-meter runs (issue 17): one factor swept over values (the paper's Figure 12:
// flow rate against the clearance), or the paper's three-factor Box-Behnken design over Table 3
// with a quadratic surface of the flow rate and the point of the box that gives a target rate.
// Each run in a directory of its own (meter.json, counts.csv, config.toml), a finished one with
// the same fingerprint reused; runs J at a time; repeats with other insertion seeds give each
// point its mean and 95 % CI.
#include "clumpkit/dem/piling/pile.hpp"
#include "clumpkit/dem/meter/seed_meter.hpp"
#include "clumpkit/shape/clump.hpp"
#include "clumpkit/study/design.hpp"
#include "clumpkit/study/response_surface.hpp"
#include "clumpkit/study/statistics.hpp"

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace clumpkit::study {

// A factor as users name it: "clearance" (mm), "angle" (degrees), "opening-time" (s), or any
// meter-config key in its own SI unit ("design.period").
struct MeterFactor {
  std::string name, key, unit;
  double to_si = 1;  // a value in `unit` times this is the key's value
};
MeterFactor meter_factor(const std::string& name);
dem::MeterConfig with_meter_factor(const dem::MeterConfig& base, const MeterFactor& f, double value);

struct MeterSweep {
  MeterFactor factor;
  std::vector<double> values;  // in the factor's unit
};
// "clearance=-10:30:5" (from, to, step; `to` included when the steps reach it) or "angle=18,20,22".
MeterSweep parse_meter_sweep(const std::string& text);

struct MeterJob {
  dem::MeterConfig config;
  std::filesystem::path dir;
  std::string label;
  dem::PilingEngine engine = dem::PilingEngine::native;  // liggghts: the deck in dir/liggghts
  int processes = 1;                                     // MPI processes for LIGGGHTS
};

struct MeterRun {
  dem::MeterResult result;
  bool failed = false, reused = false;
  std::string error;
};

// A running meter's progress, with its job's label (from the run's own thread).
using MeterProgressSink = std::function<void(const std::string& label, const dem::MeterProgress&)>;

// The jobs, `at_once` at a time; each writes meter.json, counts.csv, crossings.csv and
// config.toml into its directory, or is reused from there. One line per run through `say`, and
// each running native meter's progress through `progress`.
std::vector<MeterRun> run_meter_jobs(const std::vector<MeterJob>& jobs, const shape::Clump& clump, int at_once,
                                     const std::function<void(const std::string&)>& say = {}, const MeterProgressSink& progress = {});
std::string meter_line(const std::string& label, const dem::MeterResult& r);

struct MeterPoint {
  std::vector<double> values;  // of the factors, in their units
  std::vector<std::size_t> runs;
  Estimate flow, count;        // g/min; seeds per oscillation (over the repeats' run means)
  Estimate cut;                // seeds cut per oscillation (dem::MeterResult::cut_counts), over the repeats' run means
  std::vector<double> all_counts;  // every oscillation of every repeat
};

struct MeterCampaign {
  std::vector<MeterFactor> factors;
  std::vector<MeterRun> runs;
  std::vector<MeterPoint> points;
  // Design only:
  DesignSpec design;
  std::vector<std::pair<double, double>> ranges;  // of the factors, in their units
  QuadraticSurface surface;                       // flow rate, g/min, over the coded factors
  double target = NAN;                            // g/min
  std::vector<double> best;                       // the point of the box whose predicted flow is nearest the target
  double best_flow = NAN, best_se = NAN;
  std::vector<std::string> notes;
};

struct MeterCampaignSpec {
  dem::MeterConfig base;
  int repeats = 1;          // insertion seeds base.seed, base.seed + 1, ...
  int jobs = 1;
  std::filesystem::path dir;
  dem::PilingEngine engine = dem::PilingEngine::native;
  int processes = 1;  // MPI processes per LIGGGHTS run
  MeterProgressSink progress;  // each running meter's
};

MeterCampaign run_meter_sweep(const MeterCampaignSpec& spec, const MeterSweep& sweep, const shape::Clump& clump,
                              const std::function<void(const std::string&)>& say = {});

// The paper's Table 3: angle 18/20/22°, opening time 0.020/0.025/0.030 s, clearance 3/8/13 mm.
std::vector<std::pair<MeterFactor, std::pair<double, double>>> paper_meter_factors();
// A Box-Behnken design (3-5 factors) of meter runs, the flow rate's quadratic surface, and the
// point nearest `target` g/min (the paper's 3.58).
MeterCampaign run_meter_design(const MeterCampaignSpec& spec, const std::vector<std::pair<MeterFactor, std::pair<double, double>>>& factors,
                               const DesignSpec& design, double target, const shape::Clump& clump,
                               const std::function<void(const std::string&)>& say = {});

// sweep.md / design.md with the table, the picture (flow.svg: flow against the factor with 95 %
// CIs, next to the paper's Figure 12 values for the clearance), campaign.json, campaign.csv.
void write_meter_campaign_report(const MeterCampaign& c, const MeterCampaignSpec& spec);

}  // namespace clumpkit::study
