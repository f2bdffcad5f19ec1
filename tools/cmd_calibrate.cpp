// clumpkit calibrate CLUMP.json --measured-internal 41.1[:SD[:n]] --measured-external 46.8[:SD[:n]]
//   [--factor KEY=LO:HI ...] [--design bbd|ccd|lhs:K] [--engine native|liggghts --np K | --collect DIR]
// Parses, calls libstudy (design, piles, surfaces, optimum, confirmation, report) and prints.
#include "cli.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump_file.hpp"
#include "clumpkit/study/calibration.hpp"
#include "calibration_options.hpp"
#include "pile_run.hpp"

#include <fmt/format.h>

#include <memory>
#include <optional>

namespace clumpkit::cli {
namespace {

struct CalibrateArgs {
  std::string clump, config, dir = "out/calibration", preset = "study", engine, collect;  // engine "": native, or liggghts with --collect
  std::string measured_internal, measured_external;
  CalibrationOptions calibration;
  double tolerance = 2;
  std::optional<double> scale;
  int jobs = 1, processes = 1;
};

void calibrate(const CalibrateArgs& a) {
  if (!std::isfinite(a.tolerance) || a.tolerance <= 0 || a.tolerance > 45)
    throw Error(fmt::format("--tolerance {} is out of range; give degrees from 0 to 45", a.tolerance));
  if (a.jobs < 1 || a.jobs > 256) throw Error("--jobs must be 1 to 256");
  // --collect DIR: the piles are LIGGGHTS decks in DIR that run elsewhere; nothing runs here.
  const PileEngineChoice choice = pile_engine_choice(a.engine, a.collect, a.dir);
  const bool hand_off = choice.hand_off;
  const std::string& dir = choice.dir;
  const dem::PilingConfig base = dem::piling_preset(a.preset, "--preset");
  dem::PilingConfig config = a.config.empty() ? base : dem::load_piling_config(a.config, base);
  apply_scale_option(config, a.scale);
  const study::CalibrationSpec spec =
      calibration_spec(a.calibration, measured_option(a.measured_internal, "--measured-internal"),
                       measured_option(a.measured_external, "--measured-external"), a.tolerance, config,
                       {.engine = choice.engine, .processes = a.processes, .frames = false, .jobs = a.jobs,
                        .hand_off = hand_off, .progress = {}},
                       dir);
  const shape::Clump clump = shape::read_clump_file(a.clump).clump;

  const dem::PilingConfig& c = spec.config;
  fmt::print("box {:.0f} x {:.0f} x {:.0f} mm (scale {:g}), {} at a time, engine {}\n", c.L() * 1e3, c.H() * 1e3, c.W() * 1e3, c.scale,
             spec.piles.jobs, hand_off ? "liggghts, handed off (--collect)" : dem::piling_engine_name(choice.engine));
  std::fflush(stdout);
  const study::CalibrationResult r = run_calibration_shown(spec, clump);
  if (!r.pending.empty()) {
    print_pending_decks(dir, r.pending, a.processes, r.confirmations.empty() ? "the design" : "the confirmation at the optimum",
                        "calibrate");
    return;
  }
  study::write_calibration_report(spec, r);
  fmt::print("\n{}\nreport: {}/calibration.md (calibration.json, calibrated.toml, design/run*/, confirm/pile*/)\n", r.verdict, dir);
}

}  // namespace

void add_calibrate_command(CLI::App& app, Status&) {
  auto a = std::make_shared<CalibrateArgs>();
  CLI::App* cmd = app.add_subcommand("calibrate", "fit contact parameters to measured angles by a designed experiment of piles");
  cmd->add_option("CLUMP", a->clump, "clump file (clumpkit fit or import)")->required();
  cmd->add_option("--measured-internal", a->measured_internal, "measured internal (drained) angle, degrees: MEAN[:SD[:N]]")->required();
  cmd->add_option("--measured-external", a->measured_external, "measured external (poured) angle, degrees: MEAN[:SD[:N]]")->required();
  add_calibration_options(*cmd, a->calibration);
  cmd->add_option("--tolerance", a->tolerance, "degrees: how near the measured angles the confirmation must come")->default_val(2);
  cmd->add_option("--jobs", a->jobs, "piles run at once (threads are shared out)")->default_val(1)->check(job_range);
  cmd->add_option("--scale", a->scale, "box scale (the seeds keep their size)")->check(bounded(box_scale_bound));
  cmd->add_option("--config", a->config, "piling config (TOML) over the preset: every key not a factor");
  cmd->add_option("--preset", a->preset, "study (default), quick or paper")->default_val("study");
  cmd->add_option("--engine", a->engine, "native (the default) or liggghts");
  cmd->add_option("--collect", a->collect,
                  "hand the piles to another machine: write each as a LIGGGHTS deck in DIR (with DIR/run-decks.sh), run none here, "
                  "and read back those that have run; run again until the calibration is complete");
  cmd->add_option("--np", a->processes, "MPI processes per pile for --engine liggghts")->default_val(1)->check(process_range);
  cmd->add_option("-o,--output", a->dir, "output directory (run again to pick up where it stopped)")->default_val("out/calibration");
  cmd->callback([a] { calibrate(*a); });
}

}  // namespace clumpkit::cli
