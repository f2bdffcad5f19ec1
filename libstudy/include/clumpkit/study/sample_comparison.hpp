#pragma once
// Two samples compared as the paper compares its seed meter with the laboratory
// (sesame-dem-paper.txt, "Verification of the oscillating seed metering device"): Fisher's F test
// of equal variances, Pearson's chi-squared test of normality of each sample, and Student's t test
// of equal means (Welch's when the F test says the variances differ). Boost.Math gives every
// distribution. A sample is its values, or only its mean, variance and size (a published
// summary: the chi-squared test then needs the values and is not made).
#include <cmath>
#include <string>
#include <vector>

namespace clumpkit::study {

struct Sample {
  std::string name;            // what the reports call it ("SIM.csv", "3.722:0.3834:20")
  std::vector<double> values;  // empty for a summary
  double mean = NAN, var = NAN;  // var: unbiased, sum (x - mean)^2 / (n - 1)
  int n = 0;
  bool has_values() const { return !values.empty(); }
};
// A sample of values (at least 2, all finite; throws clumpkit::Error naming `name` otherwise).
Sample sample_of(std::string name, std::vector<double> values);
// A published summary (n >= 2, var > 0).
Sample sample_summary(std::string name, double mean, double var, int n);

// Fisher's F test of equal variances, two-sided: F = the larger variance over the smaller, its
// degrees of freedom in that order, F_crit = F(1 - alpha/2; dof_num, dof_den), p = 2 P(F' > F).
struct FTest {
  double F = NAN, F_crit = NAN, p = NAN;
  int dof_num = 0, dof_den = 0;
  bool larger_is_first = true;  // which sample's variance is on top
};
FTest f_test(const Sample& a, const Sample& b, double alpha);

// Pearson's chi-squared test of normality: `bins` equal sections between the sample's least
// and greatest value, the outer two open to -inf and +inf, expected counts from the normal
// distribution with the sample's mean and standard deviation; dof = bins - 1 - 2 (two
// parameters estimated); chi2_crit = chi2(1 - alpha; dof), p = P(chi2' > chi2).
struct ChiSquaredTest {
  double chi2 = NAN, chi2_crit = NAN, p = NAN;
  int dof = 0, bins = 0;
  std::vector<int> observed;
  std::vector<double> expected, edges;  // edges: the bins + 1 section boundaries (outer ones finite)
  double least_expected = NAN;          // below 5 the chi-squared approximation is poor (said in the notes)
  bool made = false;                    // false for a summary, or a sample with no spread
};
ChiSquaredTest chi_squared_normality(const Sample& s, int bins, double alpha);

// Student's t test of equal means, two-sided, t = (mean_a - mean_b) / se:
// pooled, se^2 = s_p^2 (1/n_a + 1/n_b), s_p^2 = ((n_a - 1) var_a + (n_b - 1) var_b) / (n_a + n_b - 2),
// dof n_a + n_b - 2; or Welch's, se^2 = var_a/n_a + var_b/n_b, Welch-Satterthwaite dof.
struct MeanTest {
  double t = NAN, t_crit = NAN, p = NAN, dof = NAN, se = NAN;
  bool welch = false;
};
MeanTest t_test(const Sample& a, const Sample& b, double alpha, bool welch);

struct Comparison {
  Sample a, b;
  double alpha = 0.05;
  FTest f;
  ChiSquaredTest chi2_a, chi2_b;
  MeanTest t;
  bool variances_equal = true, means_equal = true;
  std::vector<std::string> notes;  // what a reader must know: small expected counts, a summary without chi2, ...
};
// alpha in (0, 0.5), bins >= 4 (chi-squared needs dof >= 1); throws clumpkit::Error otherwise.
Comparison compare_samples(Sample a, Sample b, double alpha = 0.05, int bins = 6);

// The comparison as the CLI prints it (a table and the verdict in words), and as JSON under the
// keys mean, var, n (pairs), F, F_crit, p_F, chi2 (a pair, null when not made), chi2_crit, t,
// t_crit, p_t, dof_t, and more (test, alpha, dof_F, dof_chi2, p_chi2, verdict, notes).
std::string comparison_text(const Comparison& c);
std::string comparison_json(const Comparison& c);

}  // namespace clumpkit::study
