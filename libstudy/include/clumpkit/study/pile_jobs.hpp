#pragma once
// A campaign's piles run J at a time (the sphere-count study, the calibration): each pile in a
// directory of its own, a finished one with the same fingerprint reused, an unfinished one of
// its own resumed, a failure recorded as a failed result with the reason, not the end of the
// campaign.
#include "clumpkit/dem/piling/pile.hpp"
#include "clumpkit/dem/piling/piling.hpp"
#include "clumpkit/shape/clump.hpp"

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace clumpkit::study {

struct PileJob {
  dem::PilingConfig config;
  const shape::Clump* clump = nullptr;
  std::filesystem::path dir;
  std::string label;  // starts the job's progress line ("N=9   pile 1/3")
};

struct PileJobOptions {
  dem::PilingEngine engine = dem::PilingEngine::native;
  int processes = 1;  // MPI processes per LIGGGHTS pile
  bool frames = false;
  int jobs = 1;       // piles at once
  // LIGGGHTS only: run nothing here; write each pile's deck (DIR/liggghts) and read back the
  // decks that have run elsewhere (a cluster), their piles then finished as any other. A pile
  // whose deck has not run comes back pending; a deck of another config is written again.
  bool hand_off = false;
  // A running native pile's progress, with its job's label (from the pile's own thread).
  std::function<void(const std::string& label, const dem::PilingProgress&)> progress;
};

// Throws clumpkit::Error when the options cannot run: the engine missing (LIGGGHTS, mpirun), a
// process count out of range; handed-off decks need only the process count.
void check_pile_options(const PileJobOptions& options);

// One line per pile done: its label, then the angles and bulk density and `how` (" (resumed)"),
// or "failed" and `how` (": the reason").
std::string pile_line(const std::string& label, const dem::ReposeResult& r, const std::string& how = "");

// Runs one job on this thread (its directory's finished pile reused, its own unfinished run
// resumed, or run afresh; handed off as a deck); `how` receives pile_line's note of which. A pile
// that fails comes back failed with the reason in its notes.
dem::ReposeResult run_pile_job(const PileJob& job, const PileJobOptions& options, std::string& how);

// Runs the jobs, `options.jobs` at a time in list order; results in the jobs' order.
std::vector<dem::ReposeResult> run_pile_jobs(const std::vector<PileJob>& jobs, const PileJobOptions& options,
                                             const std::function<void(const std::string&)>& say = {});

// The deck directories (each job's DIR/liggghts) of the piles that came back pending: what
// write_run_decks_script runs.
std::vector<std::filesystem::path> pending_decks(const std::vector<PileJob>& jobs, const std::vector<dem::ReposeResult>& results);

// DIR/run-decks.sh: runs each pending deck in turn with `mpirun -np K liggghts` (or a cluster's
// jobs do the same), so that the campaign's next invocation reads them back.
void write_run_decks_script(const std::filesystem::path& dir, const std::vector<std::filesystem::path>& decks, int processes);

// The threads each pile gets when `jobs` run at once on this machine (config.threads 0: all cores shared out).
int threads_per_pile(int configured, int jobs);

}  // namespace clumpkit::study
