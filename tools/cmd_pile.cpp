// clumpkit pile CLUMP.json [--config FILE.toml] [--scale S] [--engine native|liggghts] [--np K] [-o DIR] [--resume]
#include "cli.hpp"
#include "clumpkit/atomic_file.hpp"
#include "clumpkit/dem/pile.hpp"
#include "clumpkit/dem/piling.hpp"
#include "clumpkit/shape/clump_file.hpp"
#include "pile_run.hpp"

#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <unistd.h>

namespace clumpkit::cli {
namespace {

struct PileArgs {
  std::string clump, config, dir = "out/pile", preset = "paper";
  std::optional<double> scale;
  long seed = -1;
  int threads = 0;
  bool quiet = false, resume = false, no_frames = false;
  std::string engine = "native";
  int processes = 1;
};

void pile(const PileArgs& a) {
  const dem::PilingConfig base = dem::piling_preset(a.preset, "--preset");
  dem::PilingConfig c = a.config.empty() ? base : dem::load_piling_config(a.config, base);
  apply_scale_option(c, a.scale);
  if (a.seed >= 0) c.seed = static_cast<std::uint64_t>(a.seed);
  if (a.threads > 0) c.threads = a.threads;
  dem::PileRequest request;
  request.dir = a.dir;
  request.engine = dem::parse_piling_engine(a.engine, "--engine");
  request.processes = a.processes;
  request.resume = a.resume;
  request.frames = !a.no_frames;
  if (!a.quiet && ::isatty(STDERR_FILENO)) request.progress = pile_progress_line();
  dem::check_piling_engine(request.engine, request.processes);
  const shape::ClumpDocument doc = shape::read_clump_file(a.clump);
  const dem::PilingPlan plan = dem::plan_piling(c, doc.clump);  // box and scale errors before any work
  fmt::print("{}: {} spheres per seed; box {:.1f} x {:.1f} x {:.1f} mm (scale {:g}), {} seeds inserted for a {:.1f} mm fill\n",
             a.clump, doc.clump.spheres.size(), c.L() * 1e3, c.H() * 1e3, c.W() * 1e3, c.scale, plan.bodies, c.fill() * 1e3);
  const dem::ReposeResult r = dem::run_pile(c, doc.clump, request);
  if (request.progress) std::cerr << "\n";
  for (const auto& n : r.notes) warn(n);
  fmt::print("{}", repose_summary(r));
  fmt::print("fill: {} seeds, bulk density {:.0f} kg/m³ (solid fraction {:.3f}); {} spheres; {:.3f} s simulated (drain ended: {}) "
             "at dt {:.3g} s in {:.1f} s\n",
             r.particles, r.bulk_density, r.solid_fraction, r.spheres, r.simulated_seconds, r.drain_end, r.time_step, r.wall_seconds);
  if (request.engine == dem::PilingEngine::liggghts)
    fmt::print("result.json, profile.svg and the LIGGGHTS deck with its dumps (liggghts/in.piling) in {}\n", a.dir);
  else
    fmt::print("result.json, profile.svg, {}checkpoint.bin in {}\n", request.frames ? "frames/frame.pvd and " : "and ", a.dir);
}

}  // namespace

void add_pile_command(CLI::App& app, Status&) {
  auto a = std::make_shared<PileArgs>();
  CLI::App* cmd = app.add_subcommand("pile", "run the paper's two-compartment piling test on a clump (docs/piling.md)");
  cmd->add_option("CLUMP", a->clump, "clump file (clumpkit fit)")->required();
  cmd->add_option("--config", a->config, "piling config (TOML): keys over the preset's values");
  cmd->add_option("--preset", a->preset, "paper (the full box, the starting set), study (the study's default) or quick")
      ->default_val("paper");
  cmd->add_option("--scale", a->scale, "shrink (or grow) the box by this factor; the seeds keep their size");
  cmd->add_option("--seed", a->seed, "insertion seed");
  cmd->add_option("--threads", a->threads, "threads for the DEM (default: all cores)");
  cmd->add_option("-o,--output", a->dir, "output directory")->default_val("out/pile");
  cmd->add_option("--engine", a->engine, "native (clumpkit's DEM) or liggghts (writes and runs a deck)")->default_val("native");
  cmd->add_option("--np", a->processes, "MPI processes for --engine liggghts")->default_val(1);
  cmd->add_flag("--resume", a->resume, "continue an interrupted run from DIR/checkpoint.bin");
  cmd->add_flag("--no-frames", a->no_frames, "no VTP frames");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress output");
  cmd->callback([a] { pile(*a); });
}

}  // namespace clumpkit::cli
