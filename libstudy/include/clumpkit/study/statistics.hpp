#pragma once
// The statistics of repeated piles: mean, standard deviation and the 95 % confidence interval
// of a small sample (Student t), laboratory values given with their spread, and Welch's t-test
// for "statistically equal" (Boost.Math for the t distribution).
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace clumpkit::study {

// A sample of pile results; the values that are not finite (a side with no angle) are left
// out and counted.
struct Estimate {
  double mean = NAN, sd = NAN;  // sd: sample standard deviation (n - 1); NaN for n < 2
  double ci95 = NAN;            // half-width of the 95 % CI: t(0.975, n - 1) sd / sqrt(n); NaN for n < 2
  int n = 0, of = 0;            // values that counted, values given
  double lo() const { return mean - ci95; }
  double hi() const { return mean + ci95; }
};
Estimate estimate(const std::vector<double>& values);

// Quantile of Student's t with `dof` degrees of freedom.
double student_t_quantile(double p, double dof);

// A measured value: mean, and when known its standard deviation over n laboratory repeats.
struct Measured {
  double mean = NAN, sd = NAN;
  int n = 0;
  bool has_spread() const { return std::isfinite(sd) && n >= 2; }
};
// The whole of `text` read as a finite number, or nothing ("", "1x", "nan", "1e400").
std::optional<double> finite_number(const std::string& text);

// "41.1", "41.1:1.2" (sd; n taken as 3, said by the caller) or "41.1:1.2:5"; errors name `what`
// and the range [lo, hi] of the mean, in `unit`.
Measured parse_measured(const std::string& text, const std::string& what, double lo = 0, double hi = 90,
                        const std::string& unit = "degrees");

struct TTest {
  double t = NAN, dof = NAN, p = NAN;  // two-sided p
  double se = NAN;                     // standard error of the difference; 0 when every value is the same (t, p then NaN)
  bool significant(double alpha = 0.05) const { return std::isfinite(p) && p < alpha; }
};
// Welch's unequal-variance t-test of the piles against the measured value (when the
// measured value has no spread, a one-sample t-test against it as exact).
TTest welch_test(const Estimate& piles, const Measured& measured);
// Welch's test between two samples of piles.
TTest welch_test(const Estimate& a, const Estimate& b);

}  // namespace clumpkit::study
