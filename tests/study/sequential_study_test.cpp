// The sequential rule of `study --until-decided` on stand-in piles drawn from known normal
// distributions: it decides the right way at about the stated error rate and stops early when
// the answer is clear.
#include "clumpkit/study/sequential_study.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <optional>
#include <random>

using namespace clumpkit::study;

namespace {

struct Truth {
  double internal_mean, external_mean, sd;
};

struct Outcome {
  SequentialState state;
  int piles = 0;  // of the first count
};

// One simulated study: `start` piles a count, then piles where the rule asks, `at_once` of them
// running as `study --until-decided --jobs` runs them: a pile is chosen whenever fewer run, from
// the piles that have ended (the running ones counted against the caps), and they end in the
// order they began.
Outcome simulate(const std::vector<Truth>& truth, const Measured& in, const Measured& ex, const SequentialRule& rule, std::mt19937_64& rng,
                 int start = 3, int at_once = 1) {
  std::vector<CountPiles> counts(truth.size());
  const auto pile = [&](std::size_t r) {
    std::normal_distribution<double> a(truth[r].internal_mean, truth[r].sd), b(truth[r].external_mean, truth[r].sd);
    counts[r].internal.push_back(a(rng)), counts[r].external.push_back(b(rng));
  };
  for (std::size_t r = 0; r < truth.size(); ++r) {
    counts[r].spheres = 9 + 6 * static_cast<int>(r);
    for (int k = 0; k < start; ++k) pile(r);
  }
  std::deque<std::size_t> running;
  for (;;) {
    SequentialState s = sequential_state(counts, in, ex, rule);
    if (!s.decided && static_cast<int>(running.size()) < at_once) {
      std::vector<int> piles, now(counts.size(), 0);
      for (const auto& c : counts) piles.push_back(static_cast<int>(c.internal.size()));
      for (std::size_t r : running) ++piles[r], ++now[r];
      if (const std::optional<NextPile> next = next_pile(s, piles, now, rule)) {
        running.push_back(static_cast<std::size_t>(next->row));
        continue;
      }
    }
    if (running.empty()) return {s, static_cast<int>(counts[0].internal.size())};
    pile(running.front());
    running.pop_front();
  }
}

const Measured lab_internal{41.1, NAN, 0}, lab_external{46.8, NAN, 0};

int median(std::vector<int> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

TEST(SequentialStudy, AFalseEqualToTheLabIsNoMoreLikelyThanAboutAlpha) {
  // The truth on the tolerance's edge: the internal angle is 2° above the lab's (not "equal
  // within 2°"); the external far off, so the study runs on the internal comparison alone.
  const SequentialRule rule;  // alpha 0.05, tolerance 2, 30 piles a count
  std::mt19937_64 rng(20261220);
  int false_equal = 0, studies = 1000;
  for (int k = 0; k < studies; ++k) {
    const Outcome o = simulate({{41.1 + rule.tolerance, 46.8 - 15, 3.0}}, lab_internal, lab_external, rule, rng);
    false_equal += o.state.comparisons[0].decided == Decided::equal;
  }
  const double rate = double(false_equal) / studies;
  RecordProperty("false_equal_rate", std::to_string(rate));
  EXPECT_LE(rate, rule.alpha + 0.015) << rate;  // alpha plus two binomial standard errors of 1000 studies
}

TEST(SequentialStudy, AFalseDifferenceFromTheLabIsNoMoreLikelyThanAboutAlpha) {
  const SequentialRule rule;
  std::mt19937_64 rng(7);
  int false_different = 0, studies = 1000;
  for (int k = 0; k < studies; ++k) {
    const Outcome o = simulate({{41.1, 46.8, 3.0}}, lab_internal, lab_external, rule, rng);
    false_different += o.state.comparisons[0].decided == Decided::different;
  }
  const double rate = double(false_different) / studies;
  RecordProperty("false_different_rate", std::to_string(rate));
  EXPECT_LE(rate, rule.alpha + 0.015) << rate;
}

TEST(SequentialStudy, AClearAnswerStopsEarlyAndTheRightWay) {
  const SequentialRule rule;
  std::mt19937_64 rng(11);
  std::vector<int> piles;
  int right = 0;
  for (int k = 0; k < 200; ++k) {
    // 10° below the lab in both angles with a pile-to-pile sd of 2°: clearly different.
    const Outcome o = simulate({{31.1, 36.8, 2.0}}, lab_internal, lab_external, rule, rng);
    piles.push_back(o.piles);
    right += o.state.decided && o.state.comparisons[0].decided == Decided::different && o.state.comparisons[1].decided == Decided::different;
  }
  EXPECT_EQ(right, 200);
  EXPECT_LE(median(piles), 4);  // the first three piles and one more decide it
  // Equal to the lab with a small spread: decided "equal" once the interval fits in ±2°.
  piles.clear();
  right = 0;
  for (int k = 0; k < 200; ++k) {
    const Outcome o = simulate({{41.1, 46.8, 1.0}}, lab_internal, lab_external, rule, rng);
    piles.push_back(o.piles);
    right += o.state.decided && o.state.comparisons[0].decided == Decided::equal && o.state.comparisons[1].decided == Decided::equal;
  }
  EXPECT_GE(right, 190);
  RecordProperty("median_piles_equal", median(piles));
  EXPECT_LE(median(piles), 8);
}

TEST(SequentialStudy, TheNextPileGoesWhereTheDecisionIsLeastSettledAndNoCountPassesItsCap) {
  const SequentialRule rule{.alpha = 0.05, .tolerance = 2, .max_piles = 6};
  // N = 9 decided (far below the lab, tight); N = 15 open (near the lab, wide): the pile is for N = 15.
  std::vector<CountPiles> counts = {{9, {30.0, 30.5, 29.5}, {35.0, 35.5, 34.5}}, {15, {38.0, 44.0, 41.0}, {40.0, 50.0, 46.0}}};
  SequentialState s = sequential_state(counts, lab_internal, lab_external, rule);
  EXPECT_FALSE(s.decided);
  ASSERT_FALSE(s.queue.empty());
  EXPECT_EQ(s.queue[0].row, 1) << s.queue[0].for_what;
  EXPECT_NE(s.queue[0].for_what.find("N = 15"), std::string::npos) << s.queue[0].for_what;
  EXPECT_EQ(s.comparisons[0].decided, Decided::different);
  // At its cap N = 15 takes no more piles; nothing else is open for it, so the study ends undecided.
  counts[1].internal = {38, 44, 41, 39, 43, 40};
  counts[1].external = {40, 50, 46, 44, 49, 43};
  s = sequential_state(counts, lab_internal, lab_external, rule);
  EXPECT_FALSE(s.decided);
  for (const auto& c : s.comparisons)
    if (c.decided == Decided::open) {
      EXPECT_TRUE(c.row == 1 || c.other == 1) << c.what;
    }
  EXPECT_TRUE(s.queue.empty() || s.queue[0].row != 1);
  // One pile a count: every comparison open; the first count's comes first.
  s = sequential_state({{9, {30.0}, {35.0}}, {15, {40.0}, {45.0}}}, lab_internal, lab_external, rule);
  EXPECT_FALSE(s.decided);
  ASSERT_FALSE(s.queue.empty());
  EXPECT_EQ(s.queue[0].row, 0);
  for (const auto& c : s.comparisons) EXPECT_EQ(c.decided, Decided::open) << c.what;
}

TEST(SequentialStudy, PilesSideBySideKeepTheErrorRatesAndTakeTheQueueInOrder) {
  // Two piles running (--jobs 2, each chosen before the other has ended): the same false "equal"
  // and false "different" rates as one at a time.
  const SequentialRule rule;
  std::mt19937_64 rng(20261225);
  int false_equal = 0, false_different = 0, studies = 1000;
  for (int k = 0; k < studies; ++k) {
    false_equal += simulate({{41.1 + rule.tolerance, 46.8 - 15, 3.0}}, lab_internal, lab_external, rule, rng, 3, 2).state.comparisons[0].decided ==
                   Decided::equal;
    false_different += simulate({{41.1, 46.8, 3.0}}, lab_internal, lab_external, rule, rng, 3, 2).state.comparisons[0].decided ==
                       Decided::different;
  }
  RecordProperty("false_equal_rate_two_running", std::to_string(double(false_equal) / studies));
  RecordProperty("false_different_rate_two_running", std::to_string(double(false_different) / studies));
  EXPECT_LE(double(false_equal) / studies, rule.alpha + 0.015) << false_equal;
  EXPECT_LE(double(false_different) / studies, rule.alpha + 0.015) << false_different;
  // The next pile: the queue's first count with no pile running, else its first, none past its cap.
  const SequentialRule capped{.alpha = 0.05, .tolerance = 2, .max_piles = 5};
  const std::vector<CountPiles> counts = {{9, {41.0, 39.0, 43.0}, {46.0, 44.0, 48.0}}, {15, {41.0, 35.0, 47.0}, {46.0, 40.0, 52.0}}};
  const SequentialState s = sequential_state(counts, lab_internal, lab_external, capped);
  ASSERT_EQ(s.queue.size(), 2u);
  EXPECT_EQ(s.queue[0].row, 1);  // the wider one first
  const auto row = [&](std::vector<int> piles, std::vector<int> running) {
    const std::optional<NextPile> p = next_pile(s, piles, running, capped);
    return p ? p->row : -1;
  };
  EXPECT_EQ(row({3, 3}, {0, 0}), 1);
  EXPECT_EQ(row({3, 4}, {0, 1}), 0);   // N = 15 has one running: N = 9's turn
  EXPECT_EQ(row({4, 4}, {1, 1}), 1);   // both running: the least settled again
  EXPECT_EQ(row({4, 5}, {1, 1}), 0);   // N = 15 at its cap of 5 (the running one counted)
  EXPECT_EQ(row({5, 5}, {0, 1}), -1);  // both at the cap: nothing to start
}
