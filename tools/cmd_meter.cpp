// clumpkit meter CLUMP.json [--config FILE.toml] [--clearance MM] [--angle DEG] [--opening-time S] [--oscillations K]
//                [--sweep FACTOR=FROM:TO:STEP | --design bbd [--target-flow G]] [--repeats R] [--jobs J]
//                [--engine native|liggghts --np K] [-o DIR]
// The oscillating seed meter (docs/seed-meter.md): seeds counted per oscillation, the flow rate,
// factor sweeps and the paper's Box-Behnken design.
#include "cli.hpp"
#include "progress_line.hpp"
#include "clumpkit/atomic_file.hpp"
#include "clumpkit/dem/meter/seed_meter.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump_file.hpp"
#include "clumpkit/shape/mesh_io.hpp"
#include "clumpkit/study/meter_campaign.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <iostream>
#include <memory>
#include <optional>
#include <unistd.h>

namespace clumpkit::cli {
namespace {

struct MeterArgs {
  std::string clump, config, dir = "out/meter", sweep, design, geometry;
  std::optional<double> clearance, angle, opening_time, target_flow;
  std::optional<int> oscillations, seeds;
  long seed = -1;
  int threads = 0, repeats = 1, jobs = 1, processes = 1;
  std::string engine = "native";
  double frames = 0;
};

dem::MeterConfig meter_config(const MeterArgs& a) {
  dem::MeterConfig c = a.config.empty() ? dem::MeterConfig{} : dem::load_meter_config(a.config);
  if (a.clearance) c = study::with_meter_factor(c, study::meter_factor("clearance"), *a.clearance);
  if (a.angle) c = study::with_meter_factor(c, study::meter_factor("angle"), *a.angle);
  if (a.opening_time) c = study::with_meter_factor(c, study::meter_factor("opening-time"), *a.opening_time);
  if (a.oscillations) c = dem::with_meter_value(c, "run.oscillations", *a.oscillations, "--oscillations");
  if (a.seeds) c = dem::with_meter_value(c, "run.seeds", *a.seeds, "--seeds");
  if (a.seed >= 0) c.seed = static_cast<std::uint64_t>(a.seed);
  if (a.threads > 0) c.threads = a.threads;
  if (a.frames > 0) c.frame_every = a.frames;
  return c;
}

void write_geometry(const dem::MeterConfig& c, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const auto g = dem::meter_geometry(c, 0.002, 0.04);
  const auto save = [&](const dem::MeshWall& w, const std::string& name) {
    shape::Mesh m{w.rest, w.triangles};
    shape::save_mesh_ascii_stl(m, dir / name, shape::LengthUnit::mm);
  };
  save(g.plate, "plate.stl");
  save(g.front, "front_wall.stl");
  write_file_atomically(dir / "meter.toml", "# The seed meter's config (docs/seed-meter.md): every key.\n" + dem::meter_config_toml(c));
  fmt::print("plate.stl (hinged at y = {:.0f} mm, z = 0), front_wall.stl (y = 0, holes up to the clearance {:.1f} mm) and meter.toml in {}; "
             "the side walls are the planes x = 0 and x = {:.0f} mm, the back wall y = {:.0f} mm (mm)\n",
             -c.pivot_to_wall * 1e3, c.clearance * 1e3, dir.string(), c.plate_width * 1e3, -c.pivot_to_wall * 1e3);
}

void meter(const MeterArgs& a) {
  const dem::MeterConfig c = meter_config(a);
  if (!a.geometry.empty()) return write_geometry(c, a.geometry);
  if (a.clump.empty()) throw Error("meter needs a clump file (CLUMP.json), or --write-geometry DIR");
  if (!a.sweep.empty() && !a.design.empty()) throw Error("give --sweep or --design, not both");
  const shape::ClumpDocument doc = shape::read_clump_file(a.clump);
  const dem::PilingEngine engine = dem::parse_piling_engine(a.engine, "--engine");
  dem::check_piling_engine(engine, a.processes);
  ProgressLine line(false);
  const study::MeterProgressSink progress = [&line](const std::string& label, const dem::MeterProgress& p) {
    line.show(fmt::format("{}  {}  t {:.3f} s of about {:.2f} s  {} seeds counted  ETA {}", label, p.phase, p.time, p.expected, p.counted,
                          human_duration(eta_seconds(p.time, p.expected, p.wall_seconds))));
  };
  const study::MeterCampaignSpec spec{.base = c, .repeats = a.repeats, .jobs = a.jobs, .dir = a.dir, .engine = engine, .processes = a.processes,
                                      .progress = progress};
  const auto say = [&line](const std::string& text) { line.out(text); };
  fmt::print("{}: {} spheres per seed; {} seeds in the hopper, {} oscillations of {:g}° in {:g} s (period {:g} s), clearance {:g} mm\n", a.clump,
             doc.clump.spheres.size(), c.seeds, c.oscillations, c.oscillation_angle_deg, c.opening_time, c.period, c.clearance * 1e3);
  if (!a.sweep.empty() || !a.design.empty()) {
    study::MeterCampaign campaign;
    if (!a.sweep.empty()) {
      campaign = study::run_meter_sweep(spec, study::parse_meter_sweep(a.sweep), doc.clump, say);
    } else {
      if (a.design != "bbd") throw Error(fmt::format("--design '{}': the meter's design is bbd (the paper's Box-Behnken over Table 3)", a.design));
      study::DesignSpec d;
      d.centre_points = 3;
      campaign = study::run_meter_design(spec, study::paper_meter_factors(), d, a.target_flow.value_or(3.58), doc.clump, say);
    }
    study::write_meter_campaign_report(campaign, spec);
    for (const auto& p : campaign.points) {
      std::string v;
      for (std::size_t f = 0; f < campaign.factors.size(); ++f) v += fmt::format("{}{} {:g} {}", f ? ", " : "", campaign.factors[f].name, p.values[f], campaign.factors[f].unit);
      fmt::print("{}: flow {:.2f}{} g/min, {:.2f} seeds per oscillation\n", v, p.flow.mean,
                 std::isfinite(p.flow.ci95) ? fmt::format(" ± {:.2f}", p.flow.ci95) : std::string(), p.count.mean);
    }
    for (const auto& n : campaign.notes) warn(n);
    fmt::print("report: {}/{}.md (campaign.json, campaign.csv{})\n", a.dir, a.design.empty() ? "sweep" : "design", a.design.empty() ? ", flow.svg" : "");
    return;
  }
  const study::MeterJob job{.config = c, .dir = a.dir, .label = "meter", .engine = engine, .processes = a.processes};
  const auto runs = study::run_meter_jobs({job}, doc.clump, 1, {}, progress);
  line.end();
  if (runs[0].failed) throw Error(runs[0].error);
  const dem::MeterResult& r = runs[0].result;
  for (const auto& n : r.notes) warn(n);
  std::vector<double> counts(r.counts.begin(), r.counts.end());
  const study::Estimate e = study::estimate(counts);
  fmt::print("seeds per oscillation: {}\n", fmt::join(r.counts, " "));
  fmt::print("mean {:.2f} ± {:.2f} (95 % CI over {} oscillations), variance {:.3f}; flow {:.2f} g/min; seeding rate {:.2f} kg/ha at {:.1f} km/h "
             "and {:.2f} m rows\n",
             e.mean, e.ci95, e.n, r.variance, r.flow_g_per_min, r.seeding_kg_per_ha, c.working_speed * 3.6, c.row_spacing);
  if (r.cut > 0) fmt::print("seeds cut per oscillation: {} ({} during the fill)\n", fmt::join(r.cut_counts, " "), r.cut_during_fill);
  fmt::print("{} seeds ({} spheres), {} left in the hopper; {:.3f} s simulated at dt {:.3g} s in {:.0f} s{}\n", r.seeds, r.spheres,
             r.left_in_hopper, r.simulated_seconds, r.time_step, r.wall_seconds, runs[0].reused ? " (finished before: reused)" : "");
  fmt::print("meter.json, counts.csv (per oscillation), crossings.csv (every seed counted) and config.toml in {}\n", a.dir);
}

}  // namespace

void add_meter_command(CLI::App& app, Status&) {
  auto a = std::make_shared<MeterArgs>();
  CLI::App* cmd = app.add_subcommand("meter", "the oscillating seed meter: seeds counted per oscillation, flow rate, sweeps, the paper's design");
  cmd->add_option("CLUMP", a->clump, "clump file (JSON)");
  cmd->add_option("--config", a->config, "meter config (TOML, docs/seed-meter.md)");
  cmd->add_option("--clearance", a->clearance, "clearance cl, mm (Table 3: 3, 8, 13)");
  cmd->add_option("--angle", a->angle, "oscillation angle, degrees (18, 20, 22)");
  cmd->add_option("--opening-time", a->opening_time, "opening time, s (0.020, 0.025, 0.030)");
  cmd->add_option("--oscillations", a->oscillations, "oscillations to count")->check(repeat_range);
  cmd->add_option("--seeds", a->seeds, "seeds in the hopper")->check(CLI::Range(1, 10000000));
  cmd->add_option("--seed", a->seed, "insertion seed (repeats use the next ones)")->check(seed_number);
  cmd->add_option("--threads", a->threads, "threads per run (default: the cores shared among --jobs)")->check(thread_range);
  cmd->add_option("--sweep", a->sweep, "a factor swept: clearance=-10:30:5, angle=18,20,22, opening-time=..., or KEY=...");
  cmd->add_option("--design", a->design, "bbd: the paper's Box-Behnken design over Table 3 with a flow-rate surface");
  cmd->add_option("--target-flow", a->target_flow, "g/min the design's optimum aims at (default the paper's 3.58)");
  cmd->add_option("--repeats", a->repeats, "runs per point, with other insertion seeds")->default_val(1)->check(repeat_range);
  cmd->add_option("--jobs", a->jobs, "runs at once")->default_val(1)->check(job_range);
  cmd->add_option("--engine", a->engine, "native (clumpkit's DEM) or liggghts (writes and runs a deck: the path for the full case)")
      ->default_val("native");
  cmd->add_option("--np", a->processes, "MPI processes for --engine liggghts")->default_val(1)->check(process_range);
  cmd->add_option("--frames", a->frames, "s between VTP frames (default none)")->check(non_negative_seconds);
  cmd->add_option("--write-geometry", a->geometry, "write the device's walls (STL, mm) and its config to DIR, run nothing");
  cmd->add_option("-o,--output", a->dir, "output directory")->default_val("out/meter");
  cmd->callback([a] { meter(*a); });
}

}  // namespace clumpkit::cli
