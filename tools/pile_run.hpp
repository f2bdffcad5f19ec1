#pragma once
// One piling run with its files (result.json, profile.svg) and terminal progress; shared by
// `clumpkit pile` and `clumpkit study`.
#include "clumpkit/dem/piling.hpp"

#include <filesystem>
#include <string>

namespace clumpkit::cli {

struct Engine {
  std::string name = "native";  // or "liggghts"
  int processes = 1;            // mpirun -np for liggghts
};

// Checks the engine name (and that LIGGGHTS is there) before any work.
void check_engine(const Engine& e);

dem::ReposeResult run_pile(const dem::PilingConfig& c, const shape::Clump& clump, const std::filesystem::path& dir,
                           bool resume, bool frames, bool progress, const Engine& engine = {});

}  // namespace clumpkit::cli
