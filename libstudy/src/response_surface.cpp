#include "clumpkit/study/response_surface.hpp"

#include "clumpkit/error.hpp"
#include "clumpkit/study/design.hpp"

#include <boost/math/distributions/fisher_f.hpp>
#include <fmt/format.h>

#include <cmath>
#include <map>

namespace clumpkit::study {

Eigen::VectorXd quadratic_row(const std::vector<double>& u) {
  const int k = static_cast<int>(u.size());
  Eigen::VectorXd x(quadratic_terms(k));
  int t = 0;
  x[t++] = 1;
  for (int i = 0; i < k; ++i) x[t++] = u[i];
  for (int i = 0; i < k; ++i) x[t++] = u[i] * u[i];
  for (int i = 0; i < k; ++i)
    for (int j = i + 1; j < k; ++j) x[t++] = u[i] * u[j];
  return x;
}

std::vector<std::string> quadratic_term_names(const std::vector<std::string>& f) {
  std::vector<std::string> names{"1"};
  for (const auto& a : f) names.push_back(a);
  for (const auto& a : f) names.push_back(a + "^2");
  for (std::size_t i = 0; i < f.size(); ++i)
    for (std::size_t j = i + 1; j < f.size(); ++j) names.push_back(f[i] + "*" + f[j]);
  return names;
}

double QuadraticSurface::predict(const std::vector<double>& u) const { return quadratic_row(u).dot(coefficients); }

std::vector<double> QuadraticSurface::gradient(const std::vector<double>& u) const {
  const int k = static_cast<int>(u.size());
  std::vector<double> g(k, 0.0);
  int t = 1;
  for (int i = 0; i < k; ++i) g[i] += coefficients[t++];                 // d(b_i u_i)/du_i
  for (int i = 0; i < k; ++i) g[i] += 2 * coefficients[t++] * u[i];      // d(b_ii u_i^2)/du_i
  for (int i = 0; i < k; ++i)
    for (int j = i + 1; j < k; ++j) {
      g[i] += coefficients[t] * u[j], g[j] += coefficients[t] * u[i];    // d(b_ij u_i u_j)
      ++t;
    }
  return g;
}

double QuadraticSurface::prediction_se(const std::vector<double>& u) const {
  const Eigen::VectorXd x = quadratic_row(u);
  return residual_sd * std::sqrt(std::max(0.0, x.dot(inverse_normal * x)));
}

QuadraticSurface fit_quadratic(const std::vector<std::vector<double>>& coded, const std::vector<double>& response,
                               const std::string& what) {
  if (coded.empty()) throw Error(fmt::format("no runs to fit the {} surface to", what));
  const int k = static_cast<int>(coded.front().size()), p = quadratic_terms(k);
  std::vector<int> used;
  for (std::size_t r = 0; r < coded.size(); ++r)
    if (std::isfinite(response[r])) used.push_back(static_cast<int>(r));
  const int n = static_cast<int>(used.size());
  if (n < p)
    throw Error(fmt::format("the {} surface has {} coefficients but only {} runs gave a value ({} failed or had no angle); "
                            "add design points or centre points",
                            what, p, n, coded.size() - used.size()));
  Eigen::MatrixXd X(n, p);
  Eigen::VectorXd y(n);
  for (int r = 0; r < n; ++r) X.row(r) = quadratic_row(coded[used[r]]).transpose(), y[r] = response[used[r]];
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
  if (qr.rank() < p)
    throw Error(fmt::format("the {} runs cannot separate the {} coefficients of a quadratic surface (rank {}); use a "
                            "Box-Behnken or central composite design, or more points",
                            what, p, qr.rank()));
  QuadraticSurface s;
  s.factors = k;
  s.runs = n;
  s.coefficients = qr.solve(y);
  s.inverse_normal = (X.transpose() * X).inverse();
  const Eigen::VectorXd e = y - X * s.coefficients;
  const double sse = e.squaredNorm(), sst = (y.array() - y.mean()).square().sum();
  s.r2 = sst > 0 ? 1 - sse / sst : 1.0;
  s.residual_sd = n > p ? std::sqrt(sse / (n - p)) : NAN;
  s.adjusted_r2 = n > p && sst > 0 ? 1 - (sse / (n - p)) / (sst / (n - 1)) : NAN;
  s.standard_errors = s.residual_sd * s.inverse_normal.diagonal().array().max(0.0).sqrt();

  // Pure error from the replicated points; lack of fit is what the surface leaves beyond it.
  std::map<std::vector<double>, std::vector<double>> groups;
  for (int r = 0; r < n; ++r) groups[coded[used[r]]].push_back(y[r]);
  double ss_pe = 0;
  for (const auto& [point, ys] : groups) {
    double m = 0;
    for (double v : ys) m += v;
    m /= static_cast<double>(ys.size());
    for (double v : ys) ss_pe += (v - m) * (v - m);
  }
  s.pure_error_dof = n - static_cast<int>(groups.size());
  s.lack_of_fit_dof = static_cast<int>(groups.size()) - p;
  s.lack_of_fit_f = s.lack_of_fit_p = NAN;
  if (s.pure_error_dof > 0 && s.lack_of_fit_dof > 0 && ss_pe > 0) {
    s.lack_of_fit_f = ((sse - ss_pe) / s.lack_of_fit_dof) / (ss_pe / s.pure_error_dof);
    const boost::math::fisher_f_distribution<double> F(s.lack_of_fit_dof, s.pure_error_dof);
    s.lack_of_fit_p = boost::math::cdf(boost::math::complement(F, std::max(0.0, s.lack_of_fit_f)));
  }
  return s;
}

}  // namespace clumpkit::study
