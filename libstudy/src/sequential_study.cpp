#include "clumpkit/study/sequential_study.hpp"

#include "clumpkit/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace clumpkit::study {
namespace {

// Decides a comparison from Welch's test of it (study/statistics) and the difference of the means.
void decide(Comparison& c, const TTest& test, double difference, const SequentialRule& rule) {
  if (!std::isfinite(test.se)) return;  // fewer than two piles with a value: open
  c.difference = difference;
  if (test.se == 0) {  // identical values: the difference is exact
    c.half_width = 0, c.p = difference == 0 ? 1.0 : 0.0;
  } else {
    c.p = test.p;
    c.half_width = student_t_quantile(1 - rule.look_alpha(), test.dof) * test.se;  // TOST: two one-sided tests at the look's level
  }
  if (c.p < rule.look_alpha()) c.decided = Decided::different;
  else if (std::abs(c.difference) + c.half_width <= rule.tolerance) c.decided = Decided::equal;
}

}  // namespace

double SequentialRule::look_alpha() const { return alpha / (1 + std::log(static_cast<double>(std::max(1, max_piles)))); }

SequentialState sequential_state(const std::vector<CountPiles>& counts, const Measured& internal, const Measured& external,
                                 const SequentialRule& rule) {
  if (!(rule.alpha > 0 && rule.alpha < 1) || !(rule.tolerance > 0) || rule.max_piles < 2)
    throw Error("the sequential rule needs 0 < alpha < 1, a positive tolerance and at least 2 piles a count");
  SequentialState s;
  std::vector<Estimate> in, ex;
  for (const auto& c : counts) in.push_back(estimate(c.internal)), ex.push_back(estimate(c.external));
  for (std::size_t r = 0; r < counts.size(); ++r)
    for (const bool is_internal : {true, false}) {
      Comparison c;
      c.row = c.other = r, c.internal = is_internal;
      const Measured& m = is_internal ? internal : external;
      c.what = fmt::format("N = {}, {} against the measured {:.1f}°", counts[r].spheres, is_internal ? "internal" : "external", m.mean);
      const Estimate& e = is_internal ? in[r] : ex[r];
      decide(c, welch_test(e, m), e.mean - m.mean, rule);
      s.comparisons.push_back(c);
    }
  for (std::size_t r = 0; r + 1 < counts.size(); ++r)
    for (const bool is_internal : {true, false}) {
      Comparison c;
      c.row = r, c.other = r + 1, c.internal = is_internal;
      c.what = fmt::format("N = {} against N = {}, {}", counts[r].spheres, counts[r + 1].spheres, is_internal ? "internal" : "external");
      const auto& e = is_internal ? in : ex;
      decide(c, welch_test(e[r], e[r + 1]), e[r].mean - e[r + 1].mean, rule);
      s.comparisons.push_back(c);
    }
  // The next pile: for the open comparison least settled (the widest interval; fewer than two
  // values first), to the count of the two whose mean is the less certain.
  const auto pile_count = [&](std::size_t r) { return static_cast<int>(counts[r].internal.size()); };
  const auto uncertainty = [&](std::size_t r, bool is_internal) {  // the variance of the count's mean
    const Estimate& e = is_internal ? in[r] : ex[r];
    return e.n >= 2 ? e.sd * e.sd / e.n : std::numeric_limits<double>::infinity();
  };
  struct Candidate {
    double width;
    NextPile pile;
  };
  std::vector<Candidate> candidates;
  s.decided = true;
  for (const auto& c : s.comparisons) {
    if (c.decided != Decided::open) continue;
    s.decided = false;
    std::size_t r = c.row;
    if (c.other != c.row && uncertainty(c.other, c.internal) > uncertainty(c.row, c.internal)) r = c.other;
    if (pile_count(r) >= rule.max_piles) r = r == c.row ? c.other : c.row;  // the other count of a pair may still take one
    if (pile_count(r) >= rule.max_piles) continue;
    const double width = std::isfinite(c.half_width) ? c.half_width : std::numeric_limits<double>::infinity();
    candidates.push_back({width, {static_cast<int>(r), c.what}});
  }
  // The widest first; of equal widths the first comparison (stable).
  std::stable_sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) { return a.width > b.width; });
  for (const auto& c : candidates)
    if (std::none_of(s.queue.begin(), s.queue.end(), [&](const NextPile& q) { return q.row == c.pile.row; })) s.queue.push_back(c.pile);
  return s;
}

std::optional<NextPile> next_pile(const SequentialState& s, const std::vector<int>& piles, const std::vector<int>& running,
                                  const SequentialRule& rule) {
  std::optional<NextPile> first;
  for (const NextPile& q : s.queue) {
    const auto r = static_cast<std::size_t>(q.row);
    if (r >= piles.size() || r >= running.size()) throw Error(fmt::format("next_pile: count {} has no pile tally", q.row));
    if (piles[r] >= rule.max_piles) continue;
    if (running[r] == 0) return q;
    if (!first) first = q;
  }
  return first;
}

}  // namespace clumpkit::study
