// clumpkit pile CLUMP.json [--config FILE.toml] [--scale S] [--engine native|liggghts] [--np K] [-o DIR] [--resume]
#include "cli.hpp"
#include "clumpkit/atomic_file.hpp"
#include "clumpkit/dem/piling/pile.hpp"
#include "clumpkit/dem/piling/piling.hpp"
#include "clumpkit/shape/clump_file.hpp"
#include "pile_run.hpp"
#include "progress_line.hpp"
#include "clumpkit/error.hpp"

#include <fmt/format.h>

#include <iostream>
#include <algorithm>
#include <memory>
#include <thread>
#include <unistd.h>

namespace clumpkit::cli {
namespace {

struct PileArgs {
  std::string clump, config, dir = "out/pile", preset = "study";
  std::optional<double> scale, time_step_fraction, shear_modulus;
  bool yes = false, dry_run = false;
  long seed = -1;
  int threads = 0;
  bool quiet = false, resume = false, no_frames = false;
  std::string engine = "native";
  int processes = 1;
};

// The plan and its cost before the work: on a terminal a pile estimated above an hour starts only
// with --yes; in a log (no one to ask) it says so and starts.
void confirm_plan(const dem::PilingPlan& plan, const shape::Clump& clump, const dem::PilingConfig& c, bool yes, bool dry_run) {
  const int threads = c.threads > 0 ? c.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const double steps = plan.expected_time / plan.time_step, cost = dem::estimated_pile_seconds(plan, clump, threads);
  fmt::print("plan: about {:.2f} s simulated at dt {:.3g} s ({:.3g} steps, {:.2g} sphere-steps): about {} on {} thread{} (an estimate)\n",
             plan.expected_time, plan.time_step, steps, dem::planned_sphere_steps(plan, clump), human_duration(cost), threads,
             threads == 1 ? "" : "s");
  if (cost <= 3600 || yes) return;
  const bool terminal = ::isatty(STDIN_FILENO) && ::isatty(STDERR_FILENO);
  if (terminal && dry_run) return warn(fmt::format("this pile is estimated at about {}; a run needs --yes", human_duration(cost)));
  if (terminal)
    throw Error(fmt::format("this pile is estimated at about {}; add --yes to start it, or choose a smaller box (--preset quick, or "
                            "--scale below {:g})",
                            human_duration(cost), c.scale));
  warn(fmt::format("this pile is estimated at about {}; {} (no terminal to ask; --yes silences this)", human_duration(cost),
                   dry_run ? "a run would start it" : "starting it"));
}

void pile(const PileArgs& a) {
  const dem::PilingConfig base = dem::piling_preset(a.preset, "--preset");
  dem::PilingConfig c = a.config.empty() ? base : dem::load_piling_config(a.config, base);
  apply_scale_option(c, a.scale);
  if (a.time_step_fraction) c = dem::with_piling_value(c, "simulation.time_step_fraction", *a.time_step_fraction, "--time-step-fraction");
  if (a.shear_modulus) c = dem::with_piling_value(c, "seed.shear_modulus", *a.shear_modulus, "--shear-modulus");
  if (a.seed >= 0) c.seed = static_cast<std::uint64_t>(a.seed);
  if (a.threads > 0) c.threads = a.threads;
  dem::PileRequest request;
  request.dir = a.dir;
  request.engine = dem::parse_piling_engine(a.engine, "--engine");
  request.processes = a.processes;
  request.resume = a.resume;
  request.frames = !a.no_frames;
  ProgressLine line(a.quiet);
  request.progress = pile_progress(line);
  dem::check_piling_engine(request.engine, request.processes);
  const shape::ClumpDocument doc = shape::read_clump_file(a.clump);
  const dem::PilingPlan plan = dem::plan_piling(c, doc.clump);  // box and scale errors before any work
  fmt::print("{}: {} spheres per seed; box {:.1f} x {:.1f} x {:.1f} mm (scale {:g}, preset {}), {} seeds inserted for a {:.1f} mm fill\n",
             a.clump, doc.clump.spheres.size(), c.L() * 1e3, c.H() * 1e3, c.W() * 1e3, c.scale, a.preset, plan.bodies, c.fill() * 1e3);
  if (request.engine == dem::PilingEngine::native) confirm_plan(plan, doc.clump, c, a.yes, a.dry_run);
  if (a.dry_run) return;
  const dem::ReposeResult r = dem::run_pile(c, doc.clump, request);
  line.end();
  for (const auto& n : r.notes) warn(n);
  fmt::print("{}", repose_summary(r));
  fmt::print("fill: {} seeds, bulk density {:.0f} kg/m³ (solid fraction {:.3f}); {} spheres; {:.3f} s simulated (drain ended: {}) "
             "at dt {:.3g} s in {:.1f} s\n",
             r.particles, r.bulk_density, r.solid_fraction, r.spheres, r.simulated_seconds, r.drain_end, r.time_step, r.wall_seconds);
  if (request.engine == dem::PilingEngine::liggghts)
    fmt::print("result.json, profile.svg and the LIGGGHTS deck with its dumps (liggghts/in.piling) in {}\n", a.dir);
  else
    fmt::print("result.json, profile.svg, final.vtp, {}checkpoint.bin in {}\n", request.frames ? "frames/frame.pvd and " : "and ", a.dir);
}

}  // namespace

void add_pile_command(CLI::App& app, Status&) {
  auto a = std::make_shared<PileArgs>();
  CLI::App* cmd = app.add_subcommand("pile", "run the paper's two-compartment piling test on a clump (docs/piling.md)");
  cmd->add_option("CLUMP", a->clump, "clump file (clumpkit fit)")->required();
  cmd->add_option("--config", a->config, "piling config (TOML): keys over the preset's values");
  cmd->add_option("--preset", a->preset, "study (the study's box, scale 0.4: minutes), quick (scale 0.2: seconds) or paper "
                                         "(the laboratory's full box and the starting set: hours)")
      ->default_val("study");
  cmd->add_option("--scale", a->scale, "shrink (or grow) the box by this factor; the seeds keep their size")->check(bounded(box_scale_bound));
  cmd->add_option("--seed", a->seed, "insertion seed")->check(seed_number);
  cmd->add_option("--time-step-fraction", a->time_step_fraction, "time step as a fraction of the smallest sphere's Rayleigh step "
                                                                 "(simulation.time_step_fraction)");
  cmd->add_option("--shear-modulus", a->shear_modulus, "the seed's shear modulus in Pa (seed.shear_modulus)");
  cmd->add_flag("--yes", a->yes, "start a pile estimated above an hour without asking");
  cmd->add_flag("--dry-run", a->dry_run, "print the plan and its estimated cost, then stop");
  cmd->add_option("--threads", a->threads, "threads for the DEM (default: all cores)")->check(thread_range);
  cmd->add_option("-o,--output", a->dir, "output directory")->default_val("out/pile");
  cmd->add_option("--engine", a->engine, "native (clumpkit's DEM) or liggghts (writes and runs a deck)")->default_val("native");
  cmd->add_option("--np", a->processes, "MPI processes for --engine liggghts")->default_val(1)->check(process_range);
  cmd->add_flag("--resume", a->resume, "continue an interrupted run from DIR/checkpoint.bin");
  cmd->add_flag("--no-frames", a->no_frames, "no VTP frames");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress output");
  cmd->callback([a] { pile(*a); });
}

}  // namespace clumpkit::cli
