// The study's statistics against closed forms: Student t quantiles, a confidence interval by
// hand, Welch's test at its own critical value (p = alpha exactly), the measured-value parser.
#include "clumpkit/study/statistics.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace clumpkit::study;

TEST(Statistics, StudentQuantilesMatchTables) {
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.7062047, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 2), 4.3026527, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 4), 2.7764451, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 1e6), 1.9599640, 1e-5);
}

TEST(Statistics, EstimateLeavesOutMissingValuesAndGivesTheTInterval) {
  const Estimate e = estimate({40, 42, NAN, 44});
  EXPECT_EQ(e.n, 3);
  EXPECT_EQ(e.of, 4);
  EXPECT_DOUBLE_EQ(e.mean, 42);
  EXPECT_DOUBLE_EQ(e.sd, 2);                                     // sqrt(((-2)^2 + 0 + 2^2) / 2)
  EXPECT_NEAR(e.ci95, 4.3026527 * 2 / std::sqrt(3.0), 1e-6);     // t(0.975, 2) s / sqrt(3)
  const Estimate one = estimate({40});
  EXPECT_DOUBLE_EQ(one.mean, 40);
  EXPECT_TRUE(std::isnan(one.ci95));
  EXPECT_EQ(estimate({NAN, NAN}).n, 0);
}

TEST(Statistics, WelchAtItsCriticalValueGivesPOfAlpha) {
  // Two samples of 3 with equal spread (sd 1): dof = 2 (n - 1) = 4, se = sqrt(2/3); a mean
  // difference of t(0.975, 4) se must give p = 0.05, and Welch must be symmetric.
  const double se = std::sqrt(2.0 / 3), diff = student_t_quantile(0.975, 4) * se;
  const Estimate a = estimate({-1, 0, 1}), b = estimate({diff - 1, diff, diff + 1});
  const TTest t = welch_test(a, b);
  EXPECT_NEAR(t.dof, 4, 1e-12);
  EXPECT_NEAR(std::abs(t.t), diff / se, 1e-12);
  EXPECT_NEAR(t.p, 0.05, 1e-9);
  EXPECT_NEAR(welch_test(b, a).p, t.p, 1e-12);
  // Against an exact measured value: the one-sample t test with n - 1 = 2 degrees of freedom.
  Measured m;
  m.mean = student_t_quantile(0.975, 2) / std::sqrt(3.0);  // sd 1, n 3
  const TTest one = welch_test(a, m);
  EXPECT_NEAR(one.dof, 2, 1e-12);
  EXPECT_NEAR(one.p, 0.05, 1e-9);
  // A measured value with its spread (sd 1 over 3 repeats) is the two-sample test against a
  // sample of that mean, spread and size.
  m.sd = 1, m.n = 3;
  EXPECT_NEAR(welch_test(a, m).p, welch_test(a, estimate({m.mean - 1, m.mean, m.mean + 1})).p, 1e-12);
  EXPECT_NEAR(welch_test(a, m).dof, 4, 1e-12);
}

TEST(Statistics, MeasuredValuesParseAndBadOnesAreRefused) {
  const Measured a = parse_measured("41.1", "--measured-internal");
  EXPECT_DOUBLE_EQ(a.mean, 41.1);
  EXPECT_FALSE(a.has_spread());
  const Measured b = parse_measured("41.1:1.5:5", "--measured-internal");
  EXPECT_DOUBLE_EQ(b.sd, 1.5);
  EXPECT_EQ(b.n, 5);
  EXPECT_EQ(parse_measured("41.1:1.5", "x").n, 3);
  using clumpkit::test::expect_error;
  expect_error([] { parse_measured("nan", "--measured-internal"); }, "--measured-internal 'nan': 'nan' is not a finite number");
  expect_error([] { parse_measured("-5", "--measured-internal"); }, "--measured-internal -5 is out of range");
  expect_error([] { parse_measured("95", "--measured-external"); }, "--measured-external 95 is out of range");
  expect_error([] { parse_measured("41:0", "--measured-internal"); }, "standard deviation 0 must be positive");
  expect_error([] { parse_measured("41:1:1.5", "--measured-internal"); }, "whole number of at least 2");
  expect_error([] { parse_measured("41:1:5:6", "--measured-internal"); }, "write MEAN, MEAN:SD or MEAN:SD:N");
}
