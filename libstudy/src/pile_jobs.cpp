#include "clumpkit/study/pile_jobs.hpp"

#include "clumpkit/atomic_file.hpp"
#include "clumpkit/dem/engine/checkpoint.hpp"
#include "clumpkit/dem/liggghts/piling_liggghts.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/value_text.hpp"
#include "clumpkit/study/job_pool.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <mutex>
#include <thread>

namespace clumpkit::study {

void write_run_decks_script(const std::filesystem::path& dir, const std::vector<std::filesystem::path>& decks, int processes) {
  std::string s = "#!/bin/sh\n# The LIGGGHTS decks clumpkit wrote and has not read back: run each here (or as a cluster's jobs,\n"
                  "# each in its own directory), then run the same clumpkit command again to collect them.\nset -e\ncd \"$(dirname \"$0\")\"\n";
  s += fmt::format("NP=${{NP:-{}}}\nexport OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1\n", processes);
  for (const auto& d : decks) {
    const std::string rel = std::filesystem::relative(d, dir).string();
    s += fmt::format("echo '{0}' && (cd '{0}' && mpirun --oversubscribe -np \"$NP\" liggghts -in in.piling -log log.liggghts > run.out 2>&1)\n", rel);
  }
  write_file_atomically(dir / "run-decks.sh", s);
  std::filesystem::permissions(dir / "run-decks.sh", std::filesystem::perms::owner_exec | std::filesystem::perms::group_exec |
                                                          std::filesystem::perms::others_exec,
                               std::filesystem::perm_options::add);
}

int threads_per_pile(int configured, int jobs) {
  if (configured > 0) return configured;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, cores / std::max(1, jobs));
}

std::string pile_line(const std::string& label, const dem::ReposeResult& r, const std::string& how) {
  if (r.failed) return fmt::format("{}: failed{}", label, how);
  if (r.pending) return fmt::format("{}: pending{}", label, how);
  return fmt::format("{}: internal {}, external {}, bulk {:.0f} kg/m³, {} seeds, {:.0f} s{}", label,
                     plus_minus(r.internal.mean_deg(), r.internal.se_deg()), plus_minus(r.external.mean_deg(), r.external.se_deg()),
                     r.bulk_density, r.particles, r.wall_seconds, how);
}

void check_pile_options(const PileJobOptions& o) {
  if (o.hand_off && o.engine != dem::PilingEngine::liggghts)
    throw Error("piles are handed to another machine as LIGGGHTS decks: use the liggghts engine");
  if (o.hand_off) dem::check_mpi_processes(o.processes);  // LIGGGHTS need not be installed where decks are only written
  else dem::check_piling_engine(o.engine, o.processes);
}

std::vector<std::filesystem::path> pending_decks(const std::vector<PileJob>& jobs, const std::vector<dem::ReposeResult>& results) {
  std::vector<std::filesystem::path> out;
  for (std::size_t j = 0; j < jobs.size() && j < results.size(); ++j)
    if (results[j].pending) out.push_back(jobs[j].dir / "liggghts");
  return out;
}

dem::ReposeResult run_pile_job(const PileJob& job, const PileJobOptions& o, std::string& how) {
  dem::PileRequest request;
  request.dir = job.dir;
  request.engine = o.engine;
  request.processes = o.processes;
  request.frames = o.frames;
  if (o.progress) request.progress = [&o, &job](const dem::PilingProgress& p) { o.progress(job.label, p); };
  // An unfinished run is resumed only when it is this pile's (the fingerprint it started with).
  const std::string fingerprint = dem::pile_fingerprint(job.config, *job.clump, o.engine);
  const auto stamp = request.dir / "fingerprint.txt";
  request.resume = o.engine == dem::PilingEngine::native && !std::filesystem::exists(request.dir / "result.json") &&
                   std::filesystem::exists(request.dir / "state.json") && read_stamp(stamp) == fingerprint;
  how = request.resume ? " (resumed)" : "";
  if (request.resume && !dem::checkpoint_is_current(request.dir / "checkpoint.bin"))
    request.resume = false, how = " (its unfinished run was an older clumpkit's: started afresh)";
  dem::ReposeResult r;
  try {
    if (auto done = dem::finished_pile(job.config, *job.clump, request)) {
      r = std::move(*done), how = " (finished before: reused)";
    } else if (o.hand_off) {
      // Read back a deck of this pile's own (its stamp) that has run; else write it afresh.
      if (read_stamp(stamp) == fingerprint && dem::pile_deck_ran(request)) {
        r = dem::collect_pile(job.config, *job.clump, request), how = " (collected: its deck ran elsewhere)";
      } else {
        std::filesystem::create_directories(request.dir);
        write_file_atomically(stamp, fingerprint + "\n");
        dem::write_pile_deck(job.config, *job.clump, request);
        r.pending = true, how = fmt::format(": its deck is written ({}), not yet run", (request.dir / "liggghts").string());
      }
    } else {
      std::filesystem::create_directories(request.dir);
      write_file_atomically(stamp, fingerprint + "\n");
      r = dem::run_pile(job.config, *job.clump, request);
    }
  } catch (const std::exception& e) {
    // One pile that fails is a result of the campaign (said in its notes), not the end of it.
    r = {};
    r.failed = true;
    r.bulk_density = r.solid_fraction = NAN;
    r.notes.push_back(fmt::format("the pile failed: {}", e.what()));
    how = fmt::format(": {}", e.what());
  }
  return r;
}

std::vector<dem::ReposeResult> run_pile_jobs(const std::vector<PileJob>& jobs, const PileJobOptions& o,
                                             const std::function<void(const std::string&)>& say) {
  check_pile_options(o);
  std::vector<dem::ReposeResult> results(jobs.size());
  std::mutex io;
  run_job_pool(jobs.size(), o.jobs, [&](std::size_t j) {
    std::string how;
    dem::ReposeResult r = run_pile_job(jobs[j], o, how);
    const std::lock_guard lock(io);
    if (say) say(pile_line(jobs[j].label, r, how));
    results[j] = std::move(r);
  });
  return results;
}

}  // namespace clumpkit::study
