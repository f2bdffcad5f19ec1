// clumpkit run SCENARIO.toml [-o DIR]
#include "cli.hpp"
#include "progress_line.hpp"
#include "clumpkit/dem/scenario/scenario.hpp"

#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <unistd.h>

namespace clumpkit::cli {
namespace {

struct RunArgs {
  std::string scenario, dir = "out/run";
  bool quiet = false, resume = false;
  double until = -1;
};

void run(const RunArgs& a) {
  dem::Scenario s = dem::load_scenario(a.scenario);
  for (const auto& n : s.notes) warn(n);
  fmt::print("{}: {} bodies, {} spheres, {} plane and {} mesh walls; dt {:.3g} s, {} steps for {:g} s\n", a.scenario,
             s.world.bodies.size(), s.world.spheres.size(), s.world.planes.size(), s.world.meshes.size(), s.world.dt,
             static_cast<long>(std::ceil(s.duration / s.world.dt)), s.duration);
  ProgressLine line(a.quiet);
  dem::RunControl control;
  control.resume = a.resume;
  control.until = a.until;
  const auto summary = dem::run_scenario(s, a.dir, [&line](const dem::RunProgress& p) {
    line.show(fmt::format("t {:.4f}/{:.4f} s  KE {:.3e} J  ETA {}", p.time, p.duration, p.kinetic_energy,
                          human_duration(eta_seconds(p.time, p.duration, p.wall_seconds))));
  }, control);
  line.end();
  fmt::print("{} steps in {:.2f} s; final kinetic energy {:.4g} J; {} frames, frame.pvd, series.csv and "
             "checkpoint.bin in {}\n",
             summary.steps, summary.wall_seconds, summary.final_kinetic_energy, summary.frames, a.dir);
}

}  // namespace

void add_run_command(CLI::App& app, Status&) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "run a DEM scenario described in TOML (docs/scenarios.md)");
  cmd->add_option("SCENARIO", a->scenario, "scenario file (TOML, SI units)")->required();
  cmd->add_option("-o,--output", a->dir, "output directory (frames, series.csv)")->default_val("out/run");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress output");
  cmd->add_flag("--resume", a->resume, "continue from DIR/checkpoint.bin (written at every output time)");
  cmd->add_option("--until", a->until, "stop at this simulated time (s), with a checkpoint")->check(non_negative_seconds);
  cmd->callback([a] { run(*a); });
}

}  // namespace clumpkit::cli
