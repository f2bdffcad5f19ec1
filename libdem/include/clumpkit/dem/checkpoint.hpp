#pragma once
// Checkpoints: the whole world state, bit for bit (binary, versioned), so a run restarted from
// one continues exactly as if it had never stopped.
#include "clumpkit/dem/world.hpp"

#include <filesystem>
#include <vector>

namespace clumpkit::dem {

struct RunCursor {
  double next_output = 0;            // s
  std::vector<double> frame_times;   // frames already written
  std::vector<int> batches_done;     // per insertion group (rain)
};

void write_checkpoint(const std::filesystem::path& path, const World& w, const RunCursor& cursor);
// Replaces the world's bodies, spheres and contact history. Throws clumpkit::Error for a
// missing, truncated or foreign file, naming it.
void read_checkpoint(const std::filesystem::path& path, World& w, RunCursor& cursor);

}  // namespace clumpkit::dem
