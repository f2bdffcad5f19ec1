#pragma once
// The clump file: versioned JSON in SI units (format "clumpkit-clump").
#include "clumpkit/shape/clump.hpp"
#include "clumpkit/shape/time_step_material.hpp"
#include "clumpkit/shape/clump_metrics.hpp"
#include "clumpkit/shape/fit_record.hpp"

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
  SourceMesh source_mesh;                // empty for a clump made by hand
  std::optional<FitRecord> fit;          // how clumpkit fitted it, if it did
};

// Gives the document freshly computed metrics, and drops the reader's notes on the file's own.
void set_metrics(ClumpDocument& doc, const ClumpMetrics& metrics);

// Adds what sphere_layout_notes says of the document's spheres, each note once.
void add_layout_notes(ClumpDocument& doc);

// The file's text (indented JSON, one trailing newline), as write_clump_file writes it.
std::string clump_file_text(const ClumpDocument& doc);
void write_clump_file(const std::filesystem::path& path, const ClumpDocument& doc);

// Reads and checks a clump file; mass properties are recomputed from the spheres (and the
// canonical frame restored) so a hand-edited or foreign file cannot carry stale values.
// Throws clumpkit::Error for a missing, truncated, foreign or newer file, or bad spheres.
ClumpDocument read_clump_file(const std::filesystem::path& path);

// FNV-1a 64-bit hash of a file's bytes, as 16 hex digits (identifies the source mesh).
std::string file_hash(const std::filesystem::path& path);

}  // namespace clumpkit::shape
