#pragma once
// The clump file: versioned JSON in SI units (format "clumpkit-clump").
#include "clumpkit/shape/clump.hpp"
#include "clumpkit/shape/time_step_material.hpp"
#include "clumpkit/shape/clump_metrics.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace clumpkit::shape {

inline constexpr int clump_file_version = 1;

struct ClumpDocument {
  Clump clump;                           // density = the effective density
  std::optional<double> particle_mass;   // kg, of one real particle
  std::optional<ClumpMetrics> metrics;   // against the source mesh
  TimeStepMaterial material;
  std::vector<std::string> notes;        // inconsistencies and warnings, said in full
  nlohmann::json source_mesh = nlohmann::json::object();
  nlohmann::json fit = nlohmann::json::object();
};

nlohmann::json to_json(const ClumpDocument& doc);
nlohmann::json to_json(const ClumpMetrics& m);
void write_clump_file(const std::filesystem::path& path, const ClumpDocument& doc);

// Reads and checks a clump file; mass properties are recomputed from the spheres (and the
// canonical frame restored) so a hand-edited or foreign file cannot carry stale values.
// Throws clumpkit::Error for a missing, truncated, foreign or newer file, or bad spheres.
ClumpDocument read_clump_file(const std::filesystem::path& path);

// FNV-1a 64-bit hash of a file's bytes, as 16 hex digits (identifies the source mesh).
std::string file_hash(const std::filesystem::path& path);

}  // namespace clumpkit::shape
