// clumpkit study MESH --counts 9,11,15,19,28 --measured-internal 41.1 --measured-external 46.8
// For each sphere count: fit, pile (R repeats), compare with the measured angles, choose N.
#include "cli.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump.hpp"
#include "clumpkit/shape/clump_document.hpp"
#include "clumpkit/shape/clump_file.hpp"
#include "clumpkit/shape/fit_clump.hpp"
#include "clumpkit/shape/mesh_health.hpp"
#include "clumpkit/shape/mesh_io.hpp"
#include "pile_run.hpp"
#include "study_report.hpp"

#include <fmt/format.h>

#include <atomic>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

namespace clumpkit::cli {
namespace {

struct StudyArgs {
  std::string mesh, counts = "9,11,15,19,28", config, dir = "out/study", units = "mm", mass = "2.70mg";
  double measured_internal = NAN, measured_external = NAN, tolerance = 2, scale = 0;
  int repeats = 1, jobs = 1;
  bool frames = false;
  Engine engine;
};

std::vector<int> parse_counts(const std::string& text) {
  std::vector<int> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    std::size_t used = 0;
    int n = 0;
    try {
      n = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || n < 1 || n > 1000)
      throw Error(fmt::format("--counts '{}': '{}' is not a sphere count from 1 to 1000; write e.g. 9,11,15,19,28", text, item));
    out.push_back(n);
  }
  if (out.empty()) throw Error("--counts is empty; write e.g. 9,11,15,19,28");
  return out;
}

void study(const StudyArgs& a) {
  if (!std::isfinite(a.measured_internal) || !std::isfinite(a.measured_external))
    throw Error("--measured-internal and --measured-external (degrees) are required: the angles to match");
  if (a.repeats < 1 || a.jobs < 1) throw Error("--repeats and --jobs must be at least 1");
  const std::vector<int> counts = parse_counts(a.counts);
  check_engine(a.engine);
  dem::PilingConfig config = a.config.empty() ? dem::PilingConfig{} : dem::load_piling_config(a.config);
  if (a.scale > 0) config.scale = a.scale;
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  config.threads = std::max(1, static_cast<int>(cores) / a.jobs);

  const shape::LengthUnit unit = shape::parse_length_unit(a.units);
  shape::Mesh mesh = shape::load_mesh(a.mesh, unit);
  std::string warning;
  shape::require_closed_solid(mesh, fmt::format("'{}'", a.mesh), &warning);
  if (!warning.empty()) warn(warning);
  std::filesystem::create_directories(a.dir);

  // Fits first (fast), so a box too small for the seeds is said before any pile runs.
  const shape::ClumpFitter fitter(mesh, shape::FitOptions{});
  shape::MassSpec spec;
  spec.mass = parse_mass(a.mass);
  std::vector<StudyRow> rows;
  for (int n : counts) {
    StudyRow row;
    row.spheres = n;
    const shape::FitResult fit = fitter.fit(n);
    row.doc = shape::make_clump_document(mesh, fit.spheres, spec, shape::TimeStepMaterial{config.seed_shear_modulus, config.seed_poisson});
    row.fit_seconds = fit.seconds;
    const auto dir = std::filesystem::path(a.dir) / fmt::format("N{:02d}", n);
    std::filesystem::create_directories(dir);
    shape::write_clump_file(dir / "clump.json", row.doc);
    const dem::PilingPlan plan = dem::plan_piling(config, row.doc.clump);
    fmt::print("N={:<3} precision {:.3f}, fitted in {:.1f} s; {} seeds to insert\n", n, row.doc.metrics->precision, fit.seconds,
               plan.bodies);
    row.piles.resize(a.repeats);
    rows.push_back(std::move(row));
  }
  std::fflush(stdout);

  // Piles: R repeats per count, J at a time, each on cores/J threads.
  struct Job {
    std::size_t row;
    int repeat;
  };
  std::vector<Job> jobs;
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (int k = 0; k < a.repeats; ++k) jobs.push_back({r, k});
  std::atomic<std::size_t> next{0};
  std::mutex io;
  std::string failure;
  const auto worker = [&] {
    for (std::size_t j; (j = next++) < jobs.size();) {
      const Job job = jobs[j];
      StudyRow& row = rows[job.row];
      dem::PilingConfig c = config;
      c.seed = config.seed + static_cast<std::uint64_t>(job.repeat);
      const auto dir = std::filesystem::path(a.dir) / fmt::format("N{:02d}", row.spheres) / fmt::format("pile{}", job.repeat + 1);
      try {
        const bool resume = std::filesystem::exists(dir / "result.json") ? false : std::filesystem::exists(dir / "state.json");
        row.piles[job.repeat] = run_pile(c, row.doc.clump, dir, resume, a.frames, false, a.engine);
        const dem::ReposeResult& r = row.piles[job.repeat];
        std::lock_guard lock(io);
        fmt::print("N={:<3} pile {}/{}: internal {:.1f}°, external {:.1f}°, bulk {:.0f} kg/m³, {} seeds, {:.0f} s{}\n", row.spheres,
                   job.repeat + 1, a.repeats, r.internal.mean_deg(), r.external.mean_deg(), r.bulk_density, r.particles,
                   r.wall_seconds, resume ? " (resumed)" : "");
        std::fflush(stdout);
      } catch (const std::exception& e) {
        std::lock_guard lock(io);
        if (failure.empty()) failure = fmt::format("N={} pile {}: {}", row.spheres, job.repeat + 1, e.what());
        next = jobs.size();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::min<int>(a.jobs, static_cast<int>(jobs.size())); ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (!failure.empty()) throw Error(failure);

  StudyInput in{a.mesh, a.measured_internal, a.measured_external, a.tolerance, config};
  const StudySummary s = summarise(in, rows);
  write_study_report(in, rows, s, a.dir);
  fmt::print("\n{}\n{}\nreport: {}/study.md (study.json, study.csv, angles.svg, cost.svg)\n", study_table(in, rows, s),
             s.verdict, a.dir);
}

}  // namespace

void add_study_command(CLI::App& app, Status&) {
  auto a = std::make_shared<StudyArgs>();
  CLI::App* cmd = app.add_subcommand("study", "fit and pile each sphere count, compare with measured angles, choose N");
  cmd->add_option("MESH", a->mesh, "seed mesh (any format assimp reads)")->required();
  cmd->add_option("--counts", a->counts, "sphere counts, comma-separated")->default_val("9,11,15,19,28");
  cmd->add_option("--measured-internal", a->measured_internal, "measured internal (drained) angle, degrees")->required();
  cmd->add_option("--measured-external", a->measured_external, "measured external (poured) angle, degrees")->required();
  cmd->add_option("--tolerance", a->tolerance, "degrees within which an angle matches")->default_val(2);
  cmd->add_option("--repeats", a->repeats, "piles per count (insertion seeds 1..R)")->default_val(1);
  cmd->add_option("--jobs", a->jobs, "piles run at once (threads are shared out)")->default_val(1);
  cmd->add_option("--scale", a->scale, "box scale (the seeds keep their size)");
  cmd->add_option("--config", a->config, "piling config (TOML)");
  cmd->add_option("--mass", a->mass, "mass of one seed (the clump's mass)")->default_val("2.70mg");
  cmd->add_option("--engine", a->engine.name, "native or liggghts")->default_val("native");
  cmd->add_option("--np", a->engine.processes, "MPI processes per pile for --engine liggghts")->default_val(1);
  cmd->add_flag("--frames", a->frames, "write VTP frames of every pile");
  add_units_option(*cmd, a->units);
  cmd->add_option("-o,--output", a->dir, "output directory")->default_val("out/study");
  cmd->callback([a] { study(*a); });
}

}  // namespace clumpkit::cli
