#include "clumpkit/study/statistics.hpp"

#include "clumpkit/error.hpp"
#include "clumpkit/value_text.hpp"

#include <boost/math/distributions/students_t.hpp>
#include <fmt/format.h>

#include <sstream>

namespace clumpkit::study {

Estimate estimate(const std::vector<double>& values) {
  Estimate e;
  e.of = static_cast<int>(values.size());
  std::vector<double> x;
  for (double v : values)
    if (std::isfinite(v)) x.push_back(v);
  e.n = static_cast<int>(x.size());
  if (x.empty()) return e;
  e.mean = 0;
  for (double v : x) e.mean += v / e.n;
  if (e.n < 2) return e;
  double ss = 0;
  for (double v : x) ss += (v - e.mean) * (v - e.mean);
  e.sd = std::sqrt(ss / (e.n - 1));                                     // s^2 = sum (x - mean)^2 / (n - 1)
  e.ci95 = student_t_quantile(0.975, e.n - 1) * e.sd / std::sqrt(e.n);  // t(0.975, n - 1) s / sqrt(n)
  return e;
}

double student_t_quantile(double p, double dof) {
  return boost::math::quantile(boost::math::students_t_distribution<double>(dof), p);
}

std::optional<double> finite_number(const std::string& text) {
  const NumberText n = read_number(text);  // strtod: a subnormal is a finite number, not "not a number"
  if (!n.why.empty() || !std::isfinite(n.value)) return std::nullopt;
  return n.value;
}

Measured parse_measured(const std::string& text, const std::string& what, double lo, double hi, const std::string& unit) {
  std::vector<double> v;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ':');) {
    const auto x = finite_number(item);
    if (!x)
      throw Error(fmt::format("{} '{}': '{}' is not a finite number; write MEAN, MEAN:SD or MEAN:SD:N (e.g. 41.1:1.5:5)", what, text, item));
    v.push_back(*x);
  }
  if (v.empty() || v.size() > 3) throw Error(fmt::format("{} '{}': write MEAN, MEAN:SD or MEAN:SD:N (e.g. 41.1:1.5:5)", what, text));
  Measured m;
  m.mean = v[0];
  if (m.mean < lo || m.mean > hi) throw Error(fmt::format("{} {:g} is out of range; give a value in [{:g}, {:g}] {}", what, m.mean, lo, hi, unit));
  if (v.size() >= 2) {
    if (!(v[1] > 0)) throw Error(fmt::format("{}: the standard deviation {:g} must be positive", what, v[1]));
    m.sd = v[1];
    m.n = 3;
  }
  if (v.size() == 3) {
    if (v[2] < 2 || v[2] != std::floor(v[2]) || v[2] > 1e6)
      throw Error(fmt::format("{}: the number of laboratory repeats {:g} must be a whole number of at least 2", what, v[2]));
    m.n = static_cast<int>(v[2]);
  }
  return m;
}

namespace {

TTest two_sided(double t, double dof) {
  TTest r;
  r.t = t, r.dof = dof;
  if (!std::isfinite(t) || !(dof > 0)) return r;
  r.p = 2 * boost::math::cdf(boost::math::complement(boost::math::students_t_distribution<double>(dof), std::abs(t)));
  return r;
}

// Welch: t = (m1 - m2) / sqrt(v1 + v2), v = s^2 / n; dof by Welch-Satterthwaite
// (v1 + v2)^2 / (v1^2 / (n1 - 1) + v2^2 / (n2 - 1)).
TTest welch(double m1, double s1, int n1, double m2, double s2, int n2) {
  const double v1 = s1 * s1 / n1, v2 = n2 > 0 ? s2 * s2 / n2 : 0;
  const double se = std::sqrt(v1 + v2);
  if (!(se > 0)) {
    TTest r;
    r.se = se;
    return r;
  }
  const double dof = (v1 + v2) * (v1 + v2) / (v1 * v1 / (n1 - 1) + (n2 > 1 ? v2 * v2 / (n2 - 1) : 0));
  TTest r = two_sided((m1 - m2) / se, dof);
  r.se = se;
  return r;
}

}  // namespace

TTest welch_test(const Estimate& piles, const Measured& measured) {
  if (piles.n < 2) return {};
  if (!measured.has_spread()) return welch(piles.mean, piles.sd, piles.n, measured.mean, 0, 0);  // one-sample t, dof n - 1
  return welch(piles.mean, piles.sd, piles.n, measured.mean, measured.sd, measured.n);
}

TTest welch_test(const Estimate& a, const Estimate& b) {
  if (a.n < 2 || b.n < 2) return {};
  return welch(a.mean, a.sd, a.n, b.mean, b.sd, b.n);
}

}  // namespace clumpkit::study
