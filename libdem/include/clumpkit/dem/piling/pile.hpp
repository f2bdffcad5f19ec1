#pragma once
// One pile on either engine, with its files: the native run (run_piling) or the LIGGGHTS deck
// (run_piling_liggghts), then DIR/result.json and DIR/profile.svg. What `clumpkit pile` runs
// and what every pile of a study or a calibration runs.
#include "clumpkit/dem/piling/piling.hpp"

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

namespace clumpkit::dem {

enum class PilingEngine { native, liggghts };
const char* piling_engine_name(PilingEngine e);
// "native" or "liggghts"; an unknown name is an error naming `what` (the setting).
PilingEngine parse_piling_engine(const std::string& name, const std::string& what = "engine");

struct PileRequest {
  std::filesystem::path dir;  // result.json, profile.svg, frames, checkpoint (native) or the deck (liggghts/)
  PilingEngine engine = PilingEngine::native;
  int processes = 1;          // MPI processes for LIGGGHTS
  bool resume = false;        // native: continue from DIR/checkpoint.bin
  bool frames = true;         // native: VTP frames
  std::function<void(const PilingProgress&)> progress;
};

// Throws clumpkit::Error before any work when the engine cannot run (LIGGGHTS or mpirun
// missing, fewer than one process).
void check_piling_engine(PilingEngine e, int processes);

// The fingerprint of a pile: piling_fingerprint of its config and clump, and the engine.
std::string pile_fingerprint(const PilingConfig& c, const shape::Clump& clump, PilingEngine e);

ReposeResult run_pile(const PilingConfig& c, const shape::Clump& clump, const PileRequest& request);

// Piles handed to another machine (a cluster): the LIGGGHTS deck written into DIR/liggghts
// without running it (the dumps and log of an earlier deck there removed), and read back once
// it has run there (pile_deck_ran: its final.dump is there), into DIR/result.json and
// DIR/profile.svg as run_pile writes them.
void write_pile_deck(const PilingConfig& c, const shape::Clump& clump, const PileRequest& request);
bool pile_deck_ran(const PileRequest& request);
ReposeResult collect_pile(const PilingConfig& c, const shape::Clump& clump, const PileRequest& request);

// The result of a pile already finished in `dir` with this config, clump and engine (the same
// fingerprint in its result.json), so that a study picks up where it stopped; else nothing.
std::optional<ReposeResult> finished_pile(const PilingConfig& c, const shape::Clump& clump, const PileRequest& request);

}  // namespace clumpkit::dem
