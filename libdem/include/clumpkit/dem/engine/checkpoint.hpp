#pragma once
// Checkpoints: the whole world state, bit for bit (binary, versioned), so a run restarted from
// one continues exactly as if it had never stopped.
#include "clumpkit/dem/engine/counter.hpp"
#include "clumpkit/dem/engine/world.hpp"

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace clumpkit::dem {

struct RunCursor {
  double next_output = 0;            // s
  std::vector<double> frame_times;   // frames already written
  std::vector<int> batches_done;     // per insertion group (rain)
  CounterState counters;             // what the scenario's counters have seen and counted
};

// `owner` names the run the checkpoint belongs to (the scenario's and its clump files' hashes,
// or the pile's fingerprint); the file ends with a checksum of everything before it.
void write_checkpoint(const std::filesystem::path& path, const World& w, const RunCursor& cursor,
                      const std::string& owner);
// Replaces the world's bodies, spheres and contact history. Throws clumpkit::Error, naming the
// file, for a missing, truncated, damaged (checksum) or foreign (another owner) checkpoint, or one
// holding non-finite values or physics that is not sane (a time outside 0 to end_time, a mass or
// moment that is not positive, an orientation that is not a rotation, a radius that is not positive).
void read_checkpoint(const std::filesystem::path& path, World& w, RunCursor& cursor, const std::string& owner,
                     double end_time = std::numeric_limits<double>::infinity());
// Whether `path` is a checkpoint this version of clumpkit writes (its format's tag), before a resume.
bool checkpoint_is_current(const std::filesystem::path& path);

}  // namespace clumpkit::dem
