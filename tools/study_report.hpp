#pragma once
// The sphere-count study's numbers and its report: table, choice of N, Markdown, JSON, CSV and
// two SVG plots (angles against N with the measured lines; cost against N).
#include "clumpkit/dem/piling.hpp"
#include "clumpkit/shape/clump_file.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace clumpkit::cli {

struct StudyRow {
  int spheres = 0;
  shape::ClumpDocument doc;
  double fit_seconds = 0;
  std::vector<dem::ReposeResult> piles;  // one per repeat
};

struct StudyInput {
  std::string mesh;
  double measured_internal = 0, measured_external = 0, tolerance = 2;
  dem::PilingConfig config;
};

struct Spread {
  double mean = NAN, sd = NAN;  // sd over the repeats (0 for one)
  int count = 0, of = 0;        // piles that gave a value, piles run
};

struct StudySummary {
  std::vector<Spread> internal, external, bulk;
  std::vector<double> wall_seconds;  // piles of the count, summed
  int chosen = -1;                   // row index
  bool within_tolerance = false;
  std::string verdict;               // one paragraph
};

StudySummary summarise(const StudyInput& in, const std::vector<StudyRow>& rows);
std::string study_table(const StudyInput& in, const std::vector<StudyRow>& rows, const StudySummary& s);  // Markdown
void write_study_report(const StudyInput& in, const std::vector<StudyRow>& rows, const StudySummary& s,
                        const std::filesystem::path& dir);

}  // namespace clumpkit::cli
