#pragma once
// `study --until-decided`: after the piles so far, which comparisons the study's verdict rests on
// are still open, and which sphere count the next pile is for. Each count's angles are compared
// with the measured ones, and each count with the next larger (the plateau); a comparison is
// decided when Welch's test finds a difference, or when the confidence interval of the difference
// lies inside ±tolerance (equal within the tolerance: two one-sided tests). Each look tests at a
// lowered level, alpha / (1 + ln max_piles), so that looking again after every pile does not
// raise the chance of a wrong decision much past alpha (sequential_study_test: 1000 simulated
// studies a case). Pure statistics on the piles' angles: stand-in piles test it.
#include "clumpkit/study/statistics.hpp"

#include <optional>
#include <string>
#include <vector>

namespace clumpkit::study {

// One count's piles: one value a pile (not finite: the pile gave no angle there).
struct CountPiles {
  int spheres = 0;
  std::vector<double> internal, external;
};

enum class Decided { open, different, equal };

struct Comparison {
  std::string what;             // "N = 9, internal against the measured 41.1°", "N = 9 against N = 15, external"
  std::size_t row = 0, other = 0;  // the count(s): other == row for a comparison with the measured value
  bool internal = true;         // which angle
  Decided decided = Decided::open;
  double difference = NAN;      // row minus the measured value (or minus `other`), degrees
  double half_width = NAN;      // of its (1 - 2 look alpha) interval: "equal" when |difference| + half_width <= tolerance
  double p = NAN;               // Welch, two-sided
};

struct SequentialRule {
  double alpha = 0.05;     // the study's level
  double tolerance = 2;    // degrees
  int max_piles = 30;      // per count: a count with this many piles gets no more
  double look_alpha() const;
};

struct NextPile {
  int row = -1;          // the count
  std::string for_what;  // the comparison it serves
};

struct SequentialState {
  std::vector<Comparison> comparisons;  // every comparison the verdict rests on
  bool decided = false;                 // none is open
  // Each count an open comparison asks for, once, the least settled first, none at max_piles:
  // queue[0] is where the next pile goes; empty when decided or every open one is at max_piles.
  std::vector<NextPile> queue;
};

SequentialState sequential_state(const std::vector<CountPiles>& counts, const Measured& internal, const Measured& external,
                                 const SequentialRule& rule);

// The next pile while others run (`--jobs`): the queue's first count with no pile running,
// else its first; none past max_piles. `piles` holds each count's piles so far, the running
// ones included, `running` those of them still running. Empty: nothing to start now.
std::optional<NextPile> next_pile(const SequentialState& s, const std::vector<int>& piles, const std::vector<int>& running,
                                  const SequentialRule& rule);

}  // namespace clumpkit::study
