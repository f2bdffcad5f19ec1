#pragma once
// Scenarios described in TOML (docs/scenarios.md): materials, interactions, walls, bodies
// (clump files or spheres) inserted in regions, duration, time step and output. SI units.
// Unknown keys and out-of-range values are errors that name the key.
#include "clumpkit/dem/engine/counter.hpp"
#include "clumpkit/dem/engine/insertion.hpp"
#include "clumpkit/dem/engine/world.hpp"

#include <filesystem>
#include <functional>
#include <string>

namespace clumpkit::dem {

struct OutputSettings {
  double every = 0.01;   // s between frames and time-series rows
  bool frames = true;    // VTP frames + .pvd
};

// A group of bodies inserted in `batches` batches, `every` seconds apart (rain insertion); the
// first batch is in place at t = 0. Batch k uses the seed seed + k.
struct InsertionGroup {
  BodyTemplate body;
  Insertion how;
  int batches = 1;
  double every = 0;
};

struct Scenario {
  World world;
  std::vector<InsertionGroup> groups;
  std::vector<Counter> counters;  // [[counter]]: series.csv count_NAME columns, counts.csv
  double duration = 0;           // s
  double max_overlap = 0.15;     // blow-up limit: overlap / radius
  OutputSettings output;
  std::vector<std::string> notes;  // e.g. bodies that did not fit in their region
  std::string identity;            // hashes of the scenario file and its clump files (checkpoint owner)
  double expected_speed = 0;       // m/s: the fastest bodies are expected to meet (scenario_speed)
  std::string expected_speed_source;  // what sets it
};

// Throws clumpkit::Error naming the file, the key and what is expected.
Scenario load_scenario(const std::filesystem::path& path);

struct RunProgress {
  double time = 0, duration = 0, kinetic_energy = 0, wall_seconds = 0;
};

struct RunSummary {
  long steps = 0;
  double wall_seconds = 0;
  double final_kinetic_energy = 0;
  std::size_t frames = 0;
};

struct RunControl {
  bool resume = false;   // continue from dir/checkpoint.bin (series.csv is appended to)
  double until = -1;     // stop at this simulated time (s) with a checkpoint; < 0: the duration
};

// Runs to the duration (or control.until), writing frames, series.csv, counts.csv (when the
// scenario has counters) and, at every output time, dir/checkpoint.bin. Stops with clumpkit::Error at a blow-up (non-finite state, or
// overlap beyond max_overlap of a radius), naming the last checkpoint.
RunSummary run_scenario(Scenario& s, const std::filesystem::path& dir,
                        const std::function<void(const RunProgress&)>& progress = {}, const RunControl& control = {});

}  // namespace clumpkit::dem
