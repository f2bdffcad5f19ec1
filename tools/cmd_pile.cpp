// clumpkit pile CLUMP.json [--config FILE.toml] [--scale S] [--engine native|liggghts] [--np K] [-o DIR] [--resume]
#include "cli.hpp"
#include "clumpkit/atomic_file.hpp"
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
  std::string clump, config, dir = "out/pile";
  double scale = 0;
  long seed = -1;
  int threads = 0;
  bool quiet = false, resume = false, no_frames = false;
  Engine engine;
};

void pile(const PileArgs& a) {
  dem::PilingConfig c = a.config.empty() ? dem::PilingConfig{} : dem::load_piling_config(a.config);
  if (a.scale > 0) c.scale = a.scale;
  if (a.seed >= 0) c.seed = static_cast<std::uint64_t>(a.seed);
  if (a.threads > 0) c.threads = a.threads;
  check_engine(a.engine);
  const shape::ClumpDocument doc = shape::read_clump_file(a.clump);
  const dem::PilingPlan plan = dem::plan_piling(c, doc.clump);  // box and scale errors before any work
  fmt::print("{}: {} spheres per seed; box {:.1f} x {:.1f} x {:.1f} mm (scale {:g}), {} seeds inserted for a {:.1f} mm fill\n",
             a.clump, doc.clump.spheres.size(), c.L() * 1e3, c.H() * 1e3, c.W() * 1e3, c.scale, plan.bodies, c.fill() * 1e3);
  const dem::ReposeResult r = run_pile(c, doc.clump, a.dir, a.resume, !a.no_frames, !a.quiet && ::isatty(STDERR_FILENO), a.engine);
  for (const auto& n : r.notes) warn(n);
  fmt::print("internal angle {:.1f}° (left {:.1f}, right {:.1f}), external angle {:.1f}° (left {:.1f}, right {:.1f})\n",
             r.internal.mean_deg(), r.internal.left.angle_deg, r.internal.right.angle_deg, r.external.mean_deg(),
             r.external.left.angle_deg, r.external.right.angle_deg);
  fmt::print("fill: {} seeds, bulk density {:.0f} kg/m³ (solid fraction {:.3f}); {} spheres; {:.3f} s simulated at dt {:.3g} s "
             "in {:.1f} s\n",
             r.particles, r.bulk_density, r.solid_fraction, r.spheres, r.simulated_seconds, r.time_step, r.wall_seconds);
  if (a.engine.name == "liggghts")
    fmt::print("result.json, profile.svg and the LIGGGHTS deck with its dumps (liggghts/in.piling) in {}\n", a.dir);
  else
    fmt::print("result.json, profile.svg, frames/frame.pvd and checkpoint.bin in {}\n", a.dir);
}

}  // namespace

void add_pile_command(CLI::App& app, Status&) {
  auto a = std::make_shared<PileArgs>();
  CLI::App* cmd = app.add_subcommand("pile", "run the paper's two-compartment piling test on a clump (docs/piling.md)");
  cmd->add_option("CLUMP", a->clump, "clump file (clumpkit fit)")->required();
  cmd->add_option("--config", a->config, "piling config (TOML); defaults: the paper's box and the starting parameter set");
  cmd->add_option("--scale", a->scale, "shrink (or grow) the box by this factor; the seeds keep their size");
  cmd->add_option("--seed", a->seed, "insertion seed");
  cmd->add_option("--threads", a->threads, "threads for the DEM (default: all cores)");
  cmd->add_option("-o,--output", a->dir, "output directory")->default_val("out/pile");
  cmd->add_option("--engine", a->engine.name, "native (clumpkit's DEM) or liggghts (writes and runs a deck)")->default_val("native");
  cmd->add_option("--np", a->engine.processes, "MPI processes for --engine liggghts")->default_val(1);
  cmd->add_flag("--resume", a->resume, "continue an interrupted run from DIR/checkpoint.bin");
  cmd->add_flag("--no-frames", a->no_frames, "no VTP frames");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress output");
  cmd->callback([a] { pile(*a); });
}

}  // namespace clumpkit::cli
