// `clumpkit compare`'s statistics against closed forms and the paper's own numbers: the pooled
// and Welch t by hand, F and chi-squared critical values against tables and identities
// (F(1, d) = t(d)^2), the normality test accepting normal quantiles and refusing a uniform
// sample, the paper's t_calc 0.7289 and t_tab 2.0211 explained, and bad input refused.
#include "clumpkit/error.hpp"
#include "clumpkit/study/sample_comparison.hpp"
#include "clumpkit/study/sample_input.hpp"
#include "clumpkit/study/statistics.hpp"
#include "support/test_meshes.hpp"

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <numeric>

using namespace clumpkit;
using namespace clumpkit::study;

namespace {

// n values at the normal quantiles ((i - 0.5) / n): as normal as a sample of n can be.
std::vector<double> normal_quantiles(int n, double mean, double sd) {
  const boost::math::normal_distribution<double> d(mean, sd);
  std::vector<double> v;
  for (int i = 1; i <= n; ++i) v.push_back(boost::math::quantile(d, (i - 0.5) / n));
  return v;
}

}  // namespace

TEST(SampleComparison, PooledAndWelchTMatchTheFormulasByHand) {
  const Sample a = sample_of("a", {1, 2, 3, 4, 5}), b = sample_of("b", {2, 4, 6, 8});
  EXPECT_DOUBLE_EQ(a.mean, 3);
  EXPECT_DOUBLE_EQ(a.var, 2.5);                     // (4 + 1 + 0 + 1 + 4) / 4
  EXPECT_NEAR(b.var, 20.0 / 3, 1e-12);              // (9 + 1 + 1 + 9) / 3
  const MeanTest pooled = t_test(a, b, 0.05, false);
  const double sp2 = (4 * 2.5 + 3 * 20.0 / 3) / 7;  // ((n_a - 1) s_a^2 + (n_b - 1) s_b^2) / (n_a + n_b - 2)
  EXPECT_DOUBLE_EQ(pooled.dof, 7);
  EXPECT_NEAR(pooled.t, (3 - 5) / std::sqrt(sp2 * (1.0 / 5 + 1.0 / 4)), 1e-12);
  EXPECT_NEAR(pooled.t_crit, 2.364624, 1e-6);       // t(0.975, 7), tables
  const MeanTest welch = t_test(a, b, 0.05, true);
  const double va = 2.5 / 5, vb = 20.0 / 3 / 4;
  EXPECT_NEAR(welch.t, -2 / std::sqrt(va + vb), 1e-12);
  EXPECT_NEAR(welch.dof, (va + vb) * (va + vb) / (va * va / 4 + vb * vb / 3), 1e-12);
  // p at the critical value is alpha, for both forms.
  const Sample c = sample_of("c", {-1, 0, 1}), d = sample_of("d", {-1 + 2.776445105 * std::sqrt(2.0 / 3), 2.776445105 * std::sqrt(2.0 / 3),
                                                                    1 + 2.776445105 * std::sqrt(2.0 / 3)});
  EXPECT_NEAR(t_test(c, d, 0.05, false).p, 0.05, 1e-8);  // equal spread, dof 4, t(0.975, 4) = 2.776445
}

TEST(SampleComparison, FAndChiSquaredCriticalValuesMatchTablesAndIdentities) {
  // F with (1, d) dof is the square of Student's t with d: F(0.95; 1, d) = t(0.975; d)^2 and
  // P(F > f) = P(|t| > sqrt f). The samples' sizes give the dof.
  const Sample one = sample_summary("1 dof", 0, 1, 2), ten = sample_summary("10 dof", 0, 4, 11);
  const FTest f = f_test(ten, one, 0.10);  // larger variance on top: dof (10, 1)
  EXPECT_EQ(f.dof_num, 10);
  EXPECT_EQ(f.dof_den, 1);
  const FTest g = f_test(one, sample_summary("big", 0, 0.25, 11), 0.10);  // 1 over 0.25: dof (1, 10)
  EXPECT_EQ(g.dof_num, 1);
  EXPECT_NEAR(g.F, 4, 1e-12);
  EXPECT_NEAR(g.F_crit, std::pow(student_t_quantile(0.975, 10), 2), 1e-9);  // F(0.95; 1, 10) = t(0.975; 10)^2
  const boost::math::students_t_distribution<double> t10(10);
  EXPECT_NEAR(g.p, 2 * 2 * boost::math::cdf(boost::math::complement(t10, 2.0)), 1e-12);  // two-sided: twice P(F > 4) = P(|t_10| > 2)
  // chi2(0.95; 3) = 7.814728 (tables; the paper's 7.82), chi2(0.95; 1) = 1.959964^2.
  const auto three = chi_squared_normality(sample_of("n", normal_quantiles(60, 0, 1)), 6, 0.05);
  EXPECT_EQ(three.dof, 3);
  EXPECT_NEAR(three.chi2_crit, 7.814728, 1e-6);
  const auto onedof = chi_squared_normality(sample_of("n", normal_quantiles(60, 0, 1)), 4, 0.05);
  EXPECT_NEAR(onedof.chi2_crit, 1.959964 * 1.959964, 1e-5);
}

TEST(SampleComparison, NormalityTestAcceptsNormalQuantilesAndRefusesAUniformSample) {
  const auto normal = chi_squared_normality(sample_of("normal", normal_quantiles(300, 4, 0.7)), 6, 0.05);
  ASSERT_TRUE(normal.made);
  EXPECT_EQ(std::accumulate(normal.observed.begin(), normal.observed.end(), 0), 300);
  EXPECT_NEAR(std::accumulate(normal.expected.begin(), normal.expected.end(), 0.0), 300, 1e-9);  // the outer bins are open
  double chi2 = 0;
  for (std::size_t k = 0; k < normal.observed.size(); ++k)
    chi2 += std::pow(normal.observed[k] - normal.expected[k], 2) / normal.expected[k];
  EXPECT_NEAR(normal.chi2, chi2, 1e-9);
  EXPECT_LT(normal.chi2, normal.chi2_crit);
  EXPECT_GT(normal.p, 0.5);
  std::vector<double> uniform;
  for (int i = 0; i < 600; ++i) uniform.push_back((i + 0.5) / 600);
  const auto flat = chi_squared_normality(sample_of("uniform", uniform), 6, 0.05);
  EXPECT_GT(flat.chi2, flat.chi2_crit);  // 100 in every section; a normal puts ~60 in the outer ones
  EXPECT_LT(flat.p, 1e-6);
}

TEST(SampleComparison, ThePapersSeedMeterStatisticsAndWhereItsArithmeticDiffers) {
  // sesame-dem-paper.txt: a_exp 3.831, S2_exp 0.5486, a_sim 3.722, S2_sim 0.3834, 20 repetitions
  // each; t_calc 0.7289 against t_tab 2.0211 at k = 38; chi2_crit 7.82 at k = 3.
  const Comparison as_variances = compare_samples(sample_summary("sim", 3.722, 0.3834, 20), sample_summary("exp", 3.831, 0.5486, 20));
  EXPECT_FALSE(as_variances.t.welch);  // F = 1.43 < F_crit(0.975; 19, 19) = 2.53
  EXPECT_NEAR(as_variances.f.F, 0.5486 / 0.3834, 1e-12);
  EXPECT_TRUE(as_variances.variances_equal);
  EXPECT_DOUBLE_EQ(as_variances.t.dof, 38);
  EXPECT_NEAR(as_variances.t.t, -0.50493, 1e-4);  // read as variances, |t| = 0.505, not the paper's 0.7289
  EXPECT_NEAR(as_variances.t.t_crit, 2.024394, 1e-6);  // t(0.975; 38); the paper's 2.0211 is t(0.975; 40)
  EXPECT_NEAR(student_t_quantile(0.975, 40), 2.0211, 1e-4);
  EXPECT_TRUE(as_variances.means_equal);
  EXPECT_FALSE(as_variances.chi2_a.made);  // a summary has no histogram
  // Read as standard deviations (variance S^2 squared), the paper's t_calc comes back to 1e-3.
  const Comparison as_sd = compare_samples(sample_summary("sim", 3.722, 0.3834 * 0.3834, 20), sample_summary("exp", 3.831, 0.5486 * 0.5486, 20));
  EXPECT_NEAR(std::abs(as_sd.t.t), 0.7289, 1e-3);
  EXPECT_TRUE(as_sd.means_equal);
  const auto j = nlohmann::json::parse(comparison_json(as_sd));
  for (const char* key : {"mean", "var", "n", "F", "F_crit", "p_F", "chi2", "chi2_crit", "t", "t_crit", "p_t", "dof_t"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["n"][1], 20);
  EXPECT_TRUE(j["chi2"][0].is_null());
  EXPECT_NEAR(j["chi2_crit"].get<double>(), 7.814728, 1e-6);
}

TEST(SampleComparison, UnequalVariancesSwitchToWelch) {
  const Sample tight = sample_of("tight", normal_quantiles(30, 10, 0.1)), wide = sample_of("wide", normal_quantiles(30, 10.5, 3));
  const Comparison c = compare_samples(tight, wide);
  EXPECT_FALSE(c.variances_equal);
  EXPECT_TRUE(c.t.welch);
  EXPECT_LT(c.t.dof, 35);  // Welch-Satterthwaite: close to n_wide - 1 = 29, not 58
  EXPECT_FALSE(c.f.larger_is_first);
  EXPECT_NE(comparison_text(c).find("Welch"), std::string::npos);
}

TEST(SampleComparison, SampleFilesAreReadByColumnAndBadInputIsRefused) {
  const auto dir = test::scratch_dir();
  test::write_text(dir / "one.txt", "# seeds per oscillation\n4\n3\n5\n\n4\n");
  EXPECT_EQ(read_sample_values((dir / "one.txt").string(), "").size(), 4u);
  test::write_text(dir / "meter.csv", "oscillation,count,mass_g\n1,4,0.01\n2,3,0.008\n3,5,0.012\n");
  const auto counts = read_sample_values((dir / "meter.csv").string(), "");  // the column headed "count"
  EXPECT_EQ(counts, (std::vector<double>{4, 3, 5}));
  EXPECT_EQ(read_sample_values((dir / "meter.csv").string(), "3")[2], 0.012);
  const Sample s = read_sample("3.831:0.5486:20", "");
  EXPECT_FALSE(s.has_values());
  EXPECT_EQ(s.n, 20);
  auto refuses = [&](const std::string& name, const std::string& text, const std::string& column, const std::string& says) {
    test::write_text(dir / name, text);
    try {
      read_sample((dir / name).string(), column);
      ADD_FAILURE() << name << " was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  refuses("word.txt", "4\nfour\n5\n", "", "line 2: 'four' is not a finite number");
  refuses("single.txt", "4\n", "", "a sample needs at least 2");
  refuses("two-cols.csv", "a,b\n1,2\n3,4\n", "", "--column");
  refuses("no-col.csv", "a,b\n1,2\n3,4\n", "c", "no column 'c'");
  refuses("short-row.csv", "a,b\n1,2\n3\n", "b", "line 3");
  refuses("inf.txt", "1\n2\n1e400\n", "", "not a finite number");
  for (const std::string bad : {"3.8:-1:20", "3.8:0.5:1", "3.8:0.5:2.5", "no-such-file.csv"}) EXPECT_THROW(read_sample(bad, ""), Error) << bad;
  EXPECT_THROW(compare_samples(s, s, 0.7), Error);
  EXPECT_THROW(compare_samples(s, s, 0.05, 3), Error);
}
