#include "clumpkit/study/pile_jobs.hpp"

#include "clumpkit/atomic_file.hpp"
#include "clumpkit/dem/checkpoint.hpp"
#include "clumpkit/study/job_pool.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <mutex>
#include <thread>

namespace clumpkit::study {

int threads_per_pile(int configured, int jobs) {
  if (configured > 0) return configured;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, cores / std::max(1, jobs));
}

std::string pile_line(const std::string& label, const dem::ReposeResult& r, const std::string& how) {
  if (r.failed) return fmt::format("{}: failed{}", label, how);
  return fmt::format("{}: internal {:.1f} ± {:.1f}°, external {:.1f} ± {:.1f}°, bulk {:.0f} kg/m³, {} seeds, {:.0f} s{}", label,
                     r.internal.mean_deg(), r.internal.se_deg(), r.external.mean_deg(), r.external.se_deg(), r.bulk_density,
                     r.particles, r.wall_seconds, how);
}

std::vector<dem::ReposeResult> run_pile_jobs(const std::vector<PileJob>& jobs, const PileJobOptions& o,
                                             const std::function<void(const std::string&)>& say) {
  dem::check_piling_engine(o.engine, o.processes);
  std::vector<dem::ReposeResult> results(jobs.size());
  std::mutex io;
  run_job_pool(jobs.size(), o.jobs, [&](std::size_t j) {
    const PileJob& job = jobs[j];
    dem::PileRequest request;
    request.dir = job.dir;
    request.engine = o.engine;
    request.processes = o.processes;
    request.frames = o.frames;
    // An unfinished run is resumed only when it is this pile's (the fingerprint it started with).
    const std::string fingerprint = dem::pile_fingerprint(job.config, *job.clump, o.engine);
    const auto stamp = request.dir / "fingerprint.txt";
    request.resume = o.engine == dem::PilingEngine::native && !std::filesystem::exists(request.dir / "result.json") &&
                     std::filesystem::exists(request.dir / "state.json") && read_stamp(stamp) == fingerprint;
    std::string how = request.resume ? " (resumed)" : "";
    if (request.resume && !dem::checkpoint_is_current(request.dir / "checkpoint.bin"))
      request.resume = false, how = " (its unfinished run was an older clumpkit's: started afresh)";
    dem::ReposeResult r;
    try {
      if (auto done = dem::finished_pile(job.config, *job.clump, request)) {
        r = std::move(*done), how = " (finished before: reused)";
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
    const std::lock_guard lock(io);
    if (say) say(pile_line(job.label, r, how));
    results[j] = std::move(r);
  });
  return results;
}

}  // namespace clumpkit::study
