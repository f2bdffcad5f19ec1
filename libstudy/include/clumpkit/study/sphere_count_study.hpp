#pragma once
// The sphere-count study (the paper's Figure 10 as a measurement): for each N, fit the clump,
// pile it R times with different insertion seeds, estimate both angles and the bulk density
// with 95 % confidence intervals, and choose N by statistics, not by the closest mean:
// the smallest N whose two angles are each statistically equal to the measured ones (Welch,
// alpha 0.05) with CIs inside the tolerance, and the smallest N beyond which more spheres no
// longer change the angles significantly.
#include "clumpkit/dem/piling/pile.hpp"
#include "clumpkit/dem/piling/piling.hpp"
#include "clumpkit/shape/clump_document.hpp"
#include "clumpkit/shape/mesh.hpp"
#include "clumpkit/study/pile_jobs.hpp"
#include "clumpkit/study/statistics.hpp"

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace clumpkit::study {

struct StudySpec {
  std::string mesh_name;            // for the report
  std::vector<int> counts{9, 11, 15, 19, 28};
  double seed_mass = 2.70e-6;       // kg of one seed (each clump's mass)
  Measured internal, external;      // the laboratory's angles (degrees)
  double tolerance = 2;             // degrees
  double alpha = 0.05;              // of the t-tests
  int repeats = 3;                  // piles per N, insertion seeds config.seed + 0 .. R - 1
  std::vector<int> piles_per_count; // when given (one per count): that count's piles instead of `repeats` (--until-decided)
  int jobs = 1;                     // piles at once (the cores are shared out)
  dem::PilingConfig config;
  dem::PilingEngine engine = dem::PilingEngine::native;
  int processes = 1;                // MPI processes per LIGGGHTS pile
  bool frames = false;
  // LIGGGHTS decks written here and run elsewhere (PileJobOptions::hand_off): the piles whose
  // decks have not run come back pending, and the study stops before its statistics.
  bool hand_off = false;
  bool quick = false;               // a preset whose piles are too small to decide N (said in the verdict)
  std::string calibration;          // when the contact set came from `study --calibrate`: where and what (said in the report)
  std::filesystem::path dir;        // N09/clump.json, N09/pile1/..., the report
  std::function<void(const std::string& label, const dem::PilingProgress&)> pile_progress;  // each running pile's
  std::vector<std::string> sequence;  // --until-decided: each pile added and what it was for (the report lists them)
};

// The piles of count `row`: spec.piles_per_count[row] when given, else spec.repeats.
int piles_of(const StudySpec& spec, std::size_t row);

struct StudyRow {
  int spheres = 0;
  shape::ClumpDocument doc;
  double fit_seconds = 0;
  std::vector<dem::ReposeResult> piles;  // one per repeat
};

struct RowSummary {
  Estimate internal, external, bulk;
  double wall_seconds = 0;            // the piles of the count, summed
  TTest vs_internal, vs_external;     // against the measured values
  bool equal = false;                 // both angles not significantly different from the measured ones
  bool precise = false;               // both 95 % CIs within the tolerance
  TTest to_next_internal, to_next_external;  // against the next larger N
};

struct StudySummary {
  std::vector<RowSummary> rows;
  int matched = -1;   // row of the smallest N statistically equal with precise CIs, or -1
  int plateau = -1;   // row of the smallest N that no larger N differs from significantly, or -1
  int closest = -1;   // row with the smallest worst-angle distance to the measured values
  std::string verdict;  // a paragraph: the choice and what would decide it
};

struct StudyProgress {
  std::string message;  // one line: a fit done, a pile done
};

// How the study's piles run (engine, processes, frames, jobs, hand-off), for run_pile_jobs and its checks.
PileJobOptions pile_options(const StudySpec& spec);

// The study's clump of n spheres fitted to the mesh, with the seed mass and the config's seed material.
shape::ClumpDocument fit_study_clump(const StudySpec& spec, const shape::Mesh& mesh, int n, double* seconds = nullptr);

// Pile k (from 0) of a count's `of` piles: insertion seed config.seed + k, in DIR/N09/pile{k+1},
// on the threads its share of the cores gives (spec.jobs at once).
PileJob study_pile_job(const StudySpec& spec, const StudyRow& row, int k, int of);

// Fits every count (a box too small is said before any pile runs), runs the piles R at a time
// as jobs, and returns the rows. Each pile is resumed when its directory holds an unfinished
// run. Throws clumpkit::Error naming the count and the pile that failed. With spec.hand_off,
// `pending` (if given) receives the deck directories not yet run; the rows are then incomplete.
std::vector<StudyRow> run_study(const StudySpec& spec, const shape::Mesh& mesh,
                                const std::function<void(const StudyProgress&)>& progress = {},
                                std::vector<std::filesystem::path>* pending = nullptr);

StudySummary summarise(const StudySpec& spec, const std::vector<StudyRow>& rows);

// Markdown table of the rows with CIs and the measured line.
std::string study_table(const StudySpec& spec, const std::vector<StudyRow>& rows, const StudySummary& s);

// study.md (table, verdict, plots, one profile picture per N, the piles' notes), study.json,
// study.csv, angles.svg, cost.svg in spec.dir.
void write_study_report(const StudySpec& spec, const std::vector<StudyRow>& rows, const StudySummary& s);

}  // namespace clumpkit::study
