#pragma once
// `study --until-decided`: after the first piles, one pile at a time for the count whose
// comparison is the least settled (study::sequential_state), `spec.jobs` of them running: each
// is chosen when a core frees, from the piles that have ended (the cores never wait for the
// slowest pile of a batch), until every comparison is decided, the budget is spent, or the open
// comparisons' counts have their most piles. The piles chosen are journalled in
// DIR/until-decided.json, so a run stopped and started again takes the same piles in the same
// order (finished ones reused, an unfinished one resumed) before it chooses more.
#include "clumpkit/study/sequential_study.hpp"
#include "clumpkit/study/sphere_count_study.hpp"

#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

namespace clumpkit::study {

struct UntilDecided {
  SequentialRule rule;                 // alpha, tolerance, most piles a count
  std::optional<double> budget_hours;  // of this run: no pile is chosen after it (journalled ones still run)
};

// Adds piles to `rows` (from run_study's first piles; spec.piles_per_count and spec.sequence
// follow them, the sequence ending with how it ended). Returns early with `pending` holding the
// deck directories when handed-off piles have not run yet.
void add_piles_until_decided(StudySpec& spec, std::vector<StudyRow>& rows, const UntilDecided& until,
                             const std::function<void(const StudyProgress&)>& progress, std::vector<std::filesystem::path>& pending);

}  // namespace clumpkit::study
