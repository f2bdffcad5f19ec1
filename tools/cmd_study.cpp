// clumpkit study MESH --counts 9,11,15,19,28 --measured-internal 41.1[:SD[:n]] --measured-external 46.8[:SD[:n]]
//   [--engine native|liggghts --np K | --collect DIR]
// Parses, calls libstudy (fit, piles, statistics, report) and prints.
#include "cli.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/mesh_health.hpp"
#include "clumpkit/shape/mesh_io.hpp"
#include "clumpkit/study/sphere_count_study.hpp"
#include "calibration_options.hpp"
#include "clumpkit/shape/clump_file.hpp"
#include "clumpkit/study/calibration.hpp"
#include "pile_run.hpp"
#include "progress_line.hpp"
#include "clumpkit/study/until_decided.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <memory>
#include <optional>

namespace clumpkit::cli {
namespace {

struct StudyArgs {
  std::string mesh, counts = "9,11,15,19,28", config, dir = "out/study", units = "mm", mass = "2.70mg", preset = "study";
  std::string measured_internal, measured_external, engine, collect;  // engine "": native, or liggghts with --collect
  double tolerance = 2;
  std::optional<double> scale;
  int repeats = 3, jobs = 1, processes = 1, calibrate_at = 0;
  bool frames = false, calibrate = false, until_decided = false;
  std::optional<double> budget_hours;
  int max_piles = 30;
  CalibrationOptions calibration;
};

// `--calibrate`: the contact set fitted at one N first (the paper calibrated before it compared
// counts); the study then runs with the calibrated config. Returns the line the report carries,
// or nothing when the calibration's piles are decks still to run (--collect: said, and the study waits).
std::optional<std::string> calibrate_first(const StudyArgs& a, study::StudySpec& spec, const shape::Mesh& mesh) {
  const int n = a.calibrate_at > 0 ? a.calibrate_at : *std::max_element(spec.counts.begin(), spec.counts.end());
  const auto dir = spec.dir / "calibration";
  study::PileJobOptions piles = study::pile_options(spec);
  piles.frames = false;  // the calibration's piles write no frames
  const study::CalibrationSpec cal = calibration_spec(a.calibration, spec.internal, spec.external, spec.tolerance, spec.config, piles, dir);
  double seconds = 0;
  const shape::ClumpDocument doc = study::fit_study_clump(spec, mesh, n, &seconds);
  std::filesystem::create_directories(dir);
  shape::write_clump_file(dir / "clump.json", doc);
  fmt::print("calibration at N={} (precision {:.3f}, fitted in {:.1f} s), {}\n", n, doc.metrics->precision, seconds, study::design_name(cal.design));
  std::fflush(stdout);
  const study::CalibrationResult r = run_calibration_shown(cal, doc.clump);
  if (!r.pending.empty()) {
    print_pending_decks(dir, r.pending, spec.processes, r.confirmations.empty() ? "the calibration's design" : "the calibration's confirmation",
                        "study");
    return std::nullopt;
  }
  study::write_calibration_report(cal, r);
  fmt::print("{}\n\n", r.verdict);
  spec.config = r.calibrated;
  std::string values;
  for (std::size_t i = 0; i < r.factors.size(); ++i) values += fmt::format("{}{} = {:.4g}", i ? ", " : "", r.factors[i].key, r.optimum[i]);
  return fmt::format("calibrated at N = {} ({}; calibration/calibration.md), {}", n, values,
                     r.confirmed ? "its confirmation piles within the tolerance of the measured angles"
                                 : "its confirmation piles NOT within the tolerance of the measured angles (the verdict there says why)");
}

void study(const StudyArgs& a) {
  study::StudySpec spec;
  spec.mesh_name = a.mesh;
  spec.internal = measured_option(a.measured_internal, "--measured-internal");
  spec.external = measured_option(a.measured_external, "--measured-external");
  if (!std::isfinite(a.tolerance) || a.tolerance <= 0 || a.tolerance > 45)
    throw Error(fmt::format("--tolerance {} is out of range; give degrees from 0 to 45", a.tolerance));
  if (a.repeats < 1 || a.repeats > 1000 || a.jobs < 1 || a.jobs > 256)
    throw Error("--repeats must be 1 to 1000 and --jobs 1 to 256");
  spec.counts = parse_sphere_counts(a.counts, "--counts");
  if (a.until_decided && a.repeats < 2) throw Error("--until-decided needs --repeats of at least 2 (a count's first piles give its spread)");
  if (a.until_decided && (a.max_piles < a.repeats || a.max_piles > 1000))
    throw Error(fmt::format("--max-piles {} must lie from --repeats ({}) to 1000", a.max_piles, a.repeats));
  if (a.budget_hours && !(std::isfinite(*a.budget_hours) && *a.budget_hours > 0))
    throw Error("--budget must be a positive number of hours");
  if (!a.until_decided && (a.budget_hours || a.max_piles != 30)) throw Error("--budget and --max-piles belong to --until-decided; add it");
  spec.tolerance = a.tolerance, spec.repeats = a.repeats, spec.jobs = a.jobs, spec.frames = a.frames;
  // --collect DIR: the piles are LIGGGHTS decks in DIR that run elsewhere; nothing runs here.
  const PileEngineChoice choice = pile_engine_choice(a.engine, a.collect, a.dir);
  spec.engine = choice.engine;
  spec.hand_off = choice.hand_off;
  spec.processes = a.processes;
  study::check_pile_options(study::pile_options(spec));  // before the mesh is read
  const dem::PilingConfig base = dem::piling_preset(a.preset, "--preset");
  spec.quick = a.preset == "quick";
  spec.config = a.config.empty() ? base : dem::load_piling_config(a.config, base);
  apply_scale_option(spec.config, a.scale);
  spec.seed_mass = parse_mass(a.mass);
  spec.dir = choice.dir;

  shape::Mesh mesh = load_mesh_warned(a.mesh, a.units);
  std::string warning;
  shape::require_closed_solid(mesh, fmt::format("'{}'", a.mesh), &warning);
  if (!warning.empty()) warn(warning);
  if (a.calibrate) {
    const auto line = calibrate_first(a, spec, mesh);
    if (!line) return;
    spec.calibration = *line;
  } else if (a.calibrate_at > 0 || !a.calibration.factors.empty() || !a.calibration.design.empty())
    throw Error("--calibrate-at, --factor and --design belong to --calibrate; add it, or leave them out");
  const dem::PilingConfig& c = spec.config;
  fmt::print("box {:.0f} x {:.0f} x {:.0f} mm (scale {:g}), {} piles per count, {} at a time, engine {}\n", c.L() * 1e3, c.H() * 1e3,
             c.W() * 1e3, c.scale, spec.repeats, spec.jobs,
             spec.hand_off ? "liggghts, handed off (--collect)" : dem::piling_engine_name(spec.engine));
  std::fflush(stdout);
  std::vector<std::filesystem::path> pending;
  ProgressLine line(false);
  spec.pile_progress = campaign_pile_progress(line);
  const auto say = [&line](const study::StudyProgress& p) { line.out(p.message); };
  auto rows = study::run_study(spec, mesh, say, &pending);
  if (a.until_decided)
    study::add_piles_until_decided(spec, rows, {.rule = {.alpha = spec.alpha, .tolerance = spec.tolerance, .max_piles = a.max_piles},
                                                .budget_hours = a.budget_hours},
                                   say, pending);
  line.end();
  if (!pending.empty()) return print_pending_decks(spec.dir, pending, spec.processes, "the study's piles", "study");
  const study::StudySummary s = study::summarise(spec, rows);
  study::write_study_report(spec, rows, s);
  fmt::print("\n{}\n{}\nreport: {}/study.md (study.json, study.csv, angles.svg, cost.svg, N*/pile*/profile.svg)\n",
             study::study_table(spec, rows, s), s.verdict, spec.dir.string());
}

}  // namespace

void add_study_command(CLI::App& app, Status&) {
  auto a = std::make_shared<StudyArgs>();
  CLI::App* cmd = app.add_subcommand("study", "fit and pile each sphere count, compare with measured angles, choose N");
  cmd->add_option("MESH", a->mesh, "seed mesh (any format assimp reads)")->required();
  cmd->add_option("--counts", a->counts, "sphere counts, comma-separated")->default_val("9,11,15,19,28");
  cmd->add_option("--measured-internal", a->measured_internal, "measured internal (drained) angle, degrees: MEAN[:SD[:N]]")->required();
  cmd->add_option("--measured-external", a->measured_external, "measured external (poured) angle, degrees: MEAN[:SD[:N]]")->required();
  cmd->add_option("--tolerance", a->tolerance, "degrees: the largest 95 % CI half-width that decides")->default_val(2);
  cmd->add_option("--repeats", a->repeats, "piles per count (insertion seeds 1..R); with --until-decided, the first piles")->default_val(3)->check(repeat_range);
  cmd->add_flag("--until-decided", a->until_decided, "after the first piles, add one pile at a time (--jobs side by side) where the "
                                                   "decision is least settled until every comparison is decided (docs/piling.md)");
  cmd->add_option("--budget", a->budget_hours, "with --until-decided: stop adding piles after this many hours");
  cmd->add_option("--max-piles", a->max_piles, "with --until-decided: the most piles a count gets")->default_val(30)->check(repeat_range);
  cmd->add_option("--jobs", a->jobs, "piles run at once (threads are shared out)")->default_val(1)->check(job_range);
  cmd->add_option("--scale", a->scale, "box scale (the seeds keep their size)")->check(bounded(box_scale_bound));
  cmd->add_option("--config", a->config, "piling config (TOML) over the study's defaults (docs/piling.md)");
  cmd->add_option("--preset", a->preset, "study (the default box and parameters), quick (a first look, too small to decide N) "
                  "or paper (the full box: hours per pile)")->default_val("study");
  cmd->add_option("--mass", a->mass, "mass of one seed (the clump's mass)")->default_val("2.70mg");
  cmd->add_option("--engine", a->engine, "native (the default) or liggghts");
  cmd->add_option("--collect", a->collect,
                  "hand the piles to another machine: write each as a LIGGGHTS deck in DIR (with DIR/run-decks.sh), run none here, "
                  "and read back those that have run; run again until the study is complete");
  cmd->add_option("--np", a->processes, "MPI processes per pile for --engine liggghts")->default_val(1)->check(process_range);
  cmd->add_flag("--frames", a->frames, "write VTP frames of every pile");
  cmd->add_flag("--calibrate", a->calibrate, "calibrate the contact set at one N first (calibrate's design, surfaces and "
                                             "confirmation), then compare the counts with it");
  cmd->add_option("--calibrate-at", a->calibrate_at, "the N to calibrate at (default the largest count)")->check(sphere_count_range);
  add_calibration_options(*cmd, a->calibration);
  add_units_option(*cmd, a->units);
  cmd->add_option("-o,--output", a->dir, "output directory")->default_val("out/study");
  cmd->callback([a] { study(*a); });
}

}  // namespace clumpkit::cli
