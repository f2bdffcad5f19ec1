#include "clumpkit/study/sample_comparison.hpp"

#include "clumpkit/error.hpp"
#include "report_format.hpp"

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <limits>
#include <utility>

namespace clumpkit::study {

namespace bm = boost::math;

Sample sample_of(std::string name, std::vector<double> values) {
  if (values.size() < 2)
    throw Error(fmt::format("{}: {} value(s); a sample needs at least 2 to have a variance", name, values.size()));
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i])) throw Error(fmt::format("{}: value {} is not a finite number", name, i + 1));
  Sample s;
  s.name = std::move(name);
  s.n = static_cast<int>(values.size());
  s.mean = 0;
  for (double v : values) s.mean += v / s.n;
  double ss = 0;
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  s.var = ss / (s.n - 1);  // s^2 = sum (x - mean)^2 / (n - 1)
  s.values = std::move(values);
  return s;
}

Sample sample_summary(std::string name, double mean, double var, int n) {
  if (!std::isfinite(mean)) throw Error(fmt::format("{}: the mean is not a finite number", name));
  if (!(var > 0) || !std::isfinite(var)) throw Error(fmt::format("{}: the variance {:g} must be a positive finite number", name, var));
  if (n < 2) throw Error(fmt::format("{}: the sample size {} must be at least 2", name, n));
  Sample s;
  s.name = std::move(name);
  s.mean = mean, s.var = var, s.n = n;
  return s;
}

FTest f_test(const Sample& a, const Sample& b, double alpha) {
  FTest r;
  r.larger_is_first = a.var >= b.var;
  const Sample& top = r.larger_is_first ? a : b;
  const Sample& bottom = r.larger_is_first ? b : a;
  r.dof_num = top.n - 1, r.dof_den = bottom.n - 1;
  if (!(bottom.var > 0)) return r;  // a sample with no spread: F is infinite, said by the caller
  r.F = top.var / bottom.var;
  const bm::fisher_f_distribution<double> F(r.dof_num, r.dof_den);
  r.F_crit = bm::quantile(F, 1 - alpha / 2);
  r.p = std::min(1.0, 2 * bm::cdf(bm::complement(F, r.F)));  // two-sided: the larger variance on top, doubled
  return r;
}

ChiSquaredTest chi_squared_normality(const Sample& s, int bins, double alpha) {
  ChiSquaredTest r;
  r.bins = bins;
  r.dof = bins - 3;  // bins - 1 - (mean and sd estimated)
  if (!s.has_values() || !(s.var > 0)) return r;
  const auto [lo_it, hi_it] = std::minmax_element(s.values.begin(), s.values.end());
  const double lo = *lo_it, hi = *hi_it, width = (hi - lo) / bins;
  for (int k = 0; k <= bins; ++k) r.edges.push_back(lo + k * width);
  r.observed.assign(bins, 0);
  for (double v : s.values) r.observed[std::min(bins - 1, static_cast<int>((v - lo) / width))] += 1;
  const bm::normal_distribution<double> normal(s.mean, std::sqrt(s.var));
  r.chi2 = 0;
  r.least_expected = std::numeric_limits<double>::infinity();
  for (int k = 0; k < bins; ++k) {
    const double p_lo = k == 0 ? 0.0 : bm::cdf(normal, r.edges[k]);
    const double p_hi = k == bins - 1 ? 1.0 : bm::cdf(normal, r.edges[k + 1]);
    const double e = s.n * (p_hi - p_lo);
    r.expected.push_back(e);
    r.least_expected = std::min(r.least_expected, e);
    r.chi2 += (r.observed[k] - e) * (r.observed[k] - e) / e;  // chi2 = sum (O - E)^2 / E
  }
  const bm::chi_squared_distribution<double> chi2(r.dof);
  r.chi2_crit = bm::quantile(chi2, 1 - alpha);
  r.p = bm::cdf(bm::complement(chi2, r.chi2));
  r.made = true;
  return r;
}

MeanTest t_test(const Sample& a, const Sample& b, double alpha, bool welch) {
  MeanTest r;
  r.welch = welch;
  const double va = a.var / a.n, vb = b.var / b.n;
  if (welch) {
    r.se = std::sqrt(va + vb);                                                         // se^2 = var_a/n_a + var_b/n_b
    r.dof = (va + vb) * (va + vb) / (va * va / (a.n - 1) + vb * vb / (b.n - 1));  // Welch-Satterthwaite
  } else {
    const double pooled = ((a.n - 1) * a.var + (b.n - 1) * b.var) / (a.n + b.n - 2);
    r.se = std::sqrt(pooled * (1.0 / a.n + 1.0 / b.n));
    r.dof = a.n + b.n - 2;
  }
  if (!(r.se > 0) || !(r.dof > 0)) return r;
  r.t = (a.mean - b.mean) / r.se;
  const bm::students_t_distribution<double> t(r.dof);
  r.t_crit = bm::quantile(t, 1 - alpha / 2);
  r.p = std::min(1.0, 2 * bm::cdf(bm::complement(t, std::abs(r.t))));
  return r;
}

Comparison compare_samples(Sample a, Sample b, double alpha, int bins) {
  if (!(alpha > 0 && alpha < 0.5)) throw Error(fmt::format("significance level alpha {:g}: give one in (0, 0.5), e.g. 0.05", alpha));
  if (bins < 4 || bins > 1000)
    throw Error(fmt::format("normality test bins {}: give 4 to 1000 sections (the normality test needs bins - 3 >= 1 degrees of freedom)", bins));
  // The tests' statistics must stay within a double: F = var_a / var_b, and Welch's degrees of
  // freedom square var / n. Samples beyond that (1e300 against 1e-300) are refused, not reported
  // as "no spread" (boost::math refused the infinite F as an internal error before).
  for (const Sample* s : {&a, &b})
    if (!(s->var / s->n <= 1e150 && (s->var == 0 || s->var / s->n >= 1e-150) && s->mean * s->mean <= 1e300))
      throw Error(fmt::format("{}: a variance of {:g} (mean {:g}) is beyond what the tests can hold in a double; give the values "
                              "in a unit that keeps them near 1 (mm instead of m, g instead of kg)",
                              s->name, s->var, s->mean));
  if (a.var > 0 && b.var > 0 && !(std::max(a.var, b.var) / std::min(a.var, b.var) <= 1e300))
    throw Error(fmt::format("{} and {}: the variances {:g} and {:g} differ by more than a double can hold; the samples cannot be "
                            "compared (check that both are in one unit)",
                            a.name, b.name, a.var, b.var));
  Comparison c;
  c.alpha = alpha;
  c.f = f_test(a, b, alpha);
  c.chi2_a = chi_squared_normality(a, bins, alpha);
  c.chi2_b = chi_squared_normality(b, bins, alpha);
  c.variances_equal = !(std::isfinite(c.f.p) && c.f.p < alpha) && std::isfinite(c.f.F);
  c.t = t_test(a, b, alpha, !c.variances_equal);
  c.means_equal = !(std::isfinite(c.t.p) && c.t.p < alpha);
  for (const auto* s : {&a, &b}) {
    if (!s->has_values()) c.notes.push_back(fmt::format("{} is a summary (mean, variance, n): its normality test needs the values", s->name));
    else if (!(s->var > 0)) c.notes.push_back(fmt::format("{} has no spread (every value {:g}): F and the normality test are undefined", s->name, s->mean));
  }
  for (const auto& [s, chi] : {std::pair{&a, &c.chi2_a}, std::pair{&b, &c.chi2_b}})
    if (chi->made && chi->least_expected < 5)
      c.notes.push_back(fmt::format("{}: the smallest expected count of the normality test is {:.2f} (< 5): its chi-squared "
                                    "approximation is rough; fewer --bins, or more values, make it firmer",
                                    s->name, chi->least_expected));
  if (!c.variances_equal && std::isfinite(c.f.F))
    c.notes.push_back("the variances differ (F test): the means are compared by Welch's t test, not the pooled one");
  c.a = std::move(a), c.b = std::move(b);
  return c;
}

namespace {

std::string verdict(const Comparison& c) {
  std::string v = fmt::format("At alpha = {:g}: ", c.alpha);
  if (!std::isfinite(c.f.F)) v += "the variances cannot be compared (a sample has no spread); ";
  else v += c.variances_equal ? "the variances are statistically equal (F < F_crit); " : "the variances differ (F > F_crit); ";
  for (const auto& [s, chi] : {std::pair{&c.a, &c.chi2_a}, std::pair{&c.b, &c.chi2_b}})
    if (chi->made)
      v += fmt::format("{} {} a normal distribution (chi2 {} chi2_crit); ", s->name, chi->chi2 < chi->chi2_crit ? "is consistent with" : "is not",
                       chi->chi2 < chi->chi2_crit ? "<" : ">=");
  if (!std::isfinite(c.t.t)) return v + "the means cannot be compared (no spread in either sample).";
  v += c.means_equal ? fmt::format("the means are statistically equal (|t| {:.4g} < t_crit {:.4g}, p = {:.3g}).", std::abs(c.t.t), c.t.t_crit, c.t.p)
                     : fmt::format("the means differ (|t| {:.4g} >= t_crit {:.4g}, p = {:.3g}).", std::abs(c.t.t), c.t.t_crit, c.t.p);
  return v;
}

std::string g(double x) { return std::isfinite(x) ? fmt::format("{:.4g}", x) : "—"; }

}  // namespace

std::string comparison_text(const Comparison& c) {
  std::string out = fmt::format("A: {}\nB: {}\n{:<28} {:>12} {:>12}\n", c.a.name, c.b.name, "", "A", "B");
  out += fmt::format("{:<28} {:>12} {:>12}\n", "n", c.a.n, c.b.n);
  out += fmt::format("{:<28} {:>12} {:>12}\n", "mean", g(c.a.mean), g(c.b.mean));
  out += fmt::format("{:<28} {:>12} {:>12}\n", "variance (n - 1)", g(c.a.var), g(c.b.var));
  out += fmt::format("{:<28} {:>12} {:>12}\n", "standard deviation", g(std::sqrt(c.a.var)), g(std::sqrt(c.b.var)));
  out += fmt::format("{:<28} {:>12} {:>12}\n", fmt::format("chi2 normality, {} bins", c.chi2_a.bins),
                     c.chi2_a.made ? g(c.chi2_a.chi2) : "—", c.chi2_b.made ? g(c.chi2_b.chi2) : "—");
  out += fmt::format("{:<28} {:>12} {:>12}\n", "  p", c.chi2_a.made ? g(c.chi2_a.p) : "—", c.chi2_b.made ? g(c.chi2_b.p) : "—");
  const auto& chi = c.chi2_a.made ? c.chi2_a : c.chi2_b;
  if (chi.made) out += fmt::format("  chi2_crit({:g}; {} dof) = {}\n", 1 - c.alpha, chi.dof, g(chi.chi2_crit));
  else out += fmt::format("  chi2_crit({:g}; {} dof) = {}\n", 1 - c.alpha, chi.dof,
                          g(bm::quantile(bm::chi_squared_distribution<double>(chi.dof), 1 - c.alpha)));
  out += fmt::format("Fisher F = {} ({}'s variance on top; {}, {} dof), F_crit({:g}) = {}, p = {}\n", g(c.f.F),
                     c.f.larger_is_first ? "A" : "B", c.f.dof_num, c.f.dof_den, 1 - c.alpha / 2, g(c.f.F_crit), g(c.f.p));
  out += fmt::format("{} t = {} ({:.4g} dof), t_crit({:g}) = {}, p = {}; A - B = {}, its se {} (95 % CI ± {})\n",
                     c.t.welch ? "Welch" : "Student (pooled)", g(c.t.t), c.t.dof, 1 - c.alpha / 2, g(c.t.t_crit), g(c.t.p),
                     g(c.a.mean - c.b.mean), g(c.t.se),
                     g(std::isfinite(c.t.dof) && c.t.dof > 0 ? student_t_quantile(0.975, c.t.dof) * c.t.se : NAN));
  for (const auto& n : c.notes) out += "note: " + n + "\n";
  return out + verdict(c) + "\n";
}

std::string comparison_json(const Comparison& c) {
  using report::num;
  using nlohmann::json;
  auto pair = [](double x, double y) { return json::array({num(x), num(y)}); };
  auto chi = [](const ChiSquaredTest& t) { return t.made ? num(t.chi2) : json(); };
  auto chi_p = [](const ChiSquaredTest& t) { return t.made ? num(t.p) : json(); };
  json j;
  j["samples"] = json::array({c.a.name, c.b.name});
  j["alpha"] = c.alpha;
  j["mean"] = pair(c.a.mean, c.b.mean);
  j["var"] = pair(c.a.var, c.b.var);
  j["n"] = json::array({c.a.n, c.b.n});
  j["F"] = num(c.f.F);
  j["F_crit"] = num(c.f.F_crit);
  j["p_F"] = num(c.f.p);
  j["dof_F"] = json::array({c.f.dof_num, c.f.dof_den});
  j["F_numerator"] = c.f.larger_is_first ? 0 : 1;
  j["chi2"] = json::array({chi(c.chi2_a), chi(c.chi2_b)});
  j["p_chi2"] = json::array({chi_p(c.chi2_a), chi_p(c.chi2_b)});
  j["dof_chi2"] = c.chi2_a.dof;
  j["bins"] = c.chi2_a.bins;
  j["chi2_crit"] = num(bm::quantile(bm::chi_squared_distribution<double>(c.chi2_a.dof), 1 - c.alpha));
  j["t"] = num(c.t.t);
  j["t_crit"] = num(c.t.t_crit);
  j["p_t"] = num(c.t.p);
  j["dof_t"] = num(c.t.dof);
  j["test"] = c.t.welch ? "welch" : "student";
  j["variances_equal"] = c.variances_equal;
  j["means_equal"] = c.means_equal;
  j["verdict"] = verdict(c);
  j["notes"] = c.notes;
  return j.dump(2) + "\n";
}

}  // namespace clumpkit::study
