// The study's choice of N from pile results with known statistics (no piles are run): the
// smallest N statistically equal to the measured angles with CIs inside the tolerance, the
// plateau, and a verdict that says what would decide when nothing matches.
#include "clumpkit/study/sphere_count_study.hpp"

#include <gtest/gtest.h>

using namespace clumpkit;
using namespace clumpkit::study;

namespace {

dem::ReposeResult pile(double internal, double external) {
  dem::ReposeResult r;
  r.internal.left.angle_deg = r.internal.right.angle_deg = internal;
  r.external.left.angle_deg = r.external.right.angle_deg = external;
  r.bulk_density = 600;
  return r;
}

StudyRow row(int n, std::vector<std::pair<double, double>> angles) {
  StudyRow r;
  r.spheres = n;
  for (auto [i, e] : angles) r.piles.push_back(pile(i, e));
  return r;
}

StudySpec spec() {
  StudySpec s;
  s.internal.mean = 41.1, s.external.mean = 46.8;
  s.tolerance = 2;
  s.config = dem::study_piling_config();
  return s;
}

}  // namespace

TEST(SphereCountChoice, SmallestStatisticallyEqualCountIsChosenAndThePlateauFound) {
  const std::vector<StudyRow> rows = {row(9, {{46, 50}, {47, 51}, {48, 52}}),
                                      row(15, {{41, 46.5}, {41.5, 47}, {40.5, 47.2}}),
                                      row(28, {{41.2, 46.9}, {40.8, 46.6}, {41.4, 47.1}})};
  const StudySummary s = summarise(spec(), rows);
  ASSERT_EQ(s.rows.size(), 3u);
  EXPECT_TRUE(s.rows[0].vs_internal.significant());
  EXPECT_FALSE(s.rows[0].equal);
  EXPECT_TRUE(s.rows[1].equal);
  EXPECT_TRUE(s.rows[1].precise);
  EXPECT_EQ(s.matched, 1);
  EXPECT_EQ(s.plateau, 1);  // N = 9 differs from 15; 15 and 28 do not differ
  EXPECT_NE(s.verdict.find("Chosen: N = 15"), std::string::npos) << s.verdict;
  EXPECT_NE(s.verdict.find("Plateau: from N = 15"), std::string::npos) << s.verdict;
}

TEST(SphereCountChoice, NothingMatchesAndTheVerdictSaysWhatWouldDecide) {
  // Every count far below the measured angles, with a tight spread: calibration, not N.
  std::vector<StudyRow> rows = {row(9, {{30, 35}, {31, 36}, {30.5, 35.5}}), row(28, {{28, 33}, {29, 34}, {28.5, 33.5}})};
  StudySummary s = summarise(spec(), rows);
  EXPECT_EQ(s.matched, -1);
  EXPECT_EQ(s.closest, 0);
  EXPECT_NE(s.verdict.find("calibration"), std::string::npos) << s.verdict;
  EXPECT_NE(s.verdict.find("a larger box"), std::string::npos) << s.verdict;
  // Means on the measured values but a spread too wide to decide: more repeats.
  rows = {row(9, {{35, 40}, {47, 53}, {41, 47}})};
  s = summarise(spec(), rows);
  EXPECT_FALSE(s.rows[0].precise);
  EXPECT_TRUE(s.rows[0].equal);
  EXPECT_EQ(s.matched, -1);
  EXPECT_NE(s.verdict.find("more repeats"), std::string::npos) << s.verdict;
}

TEST(SphereCountChoice, ASideWithoutAnAngleCountsAsMissingNotAsZero) {
  std::vector<StudyRow> rows = {row(9, {{41, 46.8}, {41.2, 46.9}, {41.1, 46.7}})};
  rows[0].piles[2].internal.left.angle_deg = rows[0].piles[2].internal.right.angle_deg = NAN;
  const StudySummary s = summarise(spec(), rows);
  EXPECT_EQ(s.rows[0].internal.n, 2);
  EXPECT_EQ(s.rows[0].internal.of, 3);
  EXPECT_NEAR(s.rows[0].internal.mean, 41.1, 1e-12);
}

TEST(SphereCountChoice, AFailedPileIsCountedAsMissingAndNamedInTheVerdict) {
  std::vector<StudyRow> rows = {row(9, {{41, 46.8}, {41.2, 46.9}, {41.1, 46.7}})};
  rows[0].piles[1] = {};
  rows[0].piles[1].failed = true;
  rows[0].piles[1].bulk_density = NAN;
  rows[0].piles[1].notes = {"the pile failed: the piling run blew up"};
  const StudySummary s = summarise(spec(), rows);
  EXPECT_EQ(s.rows[0].internal.n, 2);
  EXPECT_EQ(s.rows[0].bulk.n, 2);
  EXPECT_NE(s.verdict.find("Failed piles, counted as missing (their notes say why): N = 9 pile 2"), std::string::npos) << s.verdict;
}
