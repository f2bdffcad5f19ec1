#pragma once
// A full quadratic response surface y = b0 + sum b_i u_i + sum b_ii u_i^2 + sum_{i<j} b_ij u_i u_j
// in coded factors u, fitted by least squares to designed runs, with the statistics a reader
// needs to trust it (Montgomery, Design and Analysis of Experiments, ch. 10-11): R², adjusted
// R², the residual standard deviation, each coefficient's standard error, the lack-of-fit F
// test against the replicates' pure error, and the standard error of a predicted mean.
#include <Eigen/Dense>

#include <string>
#include <vector>

namespace clumpkit::study {

struct QuadraticSurface {
  int factors = 0;
  Eigen::VectorXd coefficients;   // in the order of quadratic_term_names
  Eigen::VectorXd standard_errors;
  Eigen::MatrixXd inverse_normal; // (X^T X)^-1, for the prediction error
  int runs = 0;                   // runs used (finite responses)
  double r2 = 0, adjusted_r2 = 0;
  double residual_sd = 0;         // sqrt(SSE / (n - p)); NaN when n = p
  // Lack of fit: F = (SS_lof / df_lof) / (SS_pe / df_pe), p from the F distribution; NaN
  // when the runs have no replicates or no spare distinct points.
  double lack_of_fit_f = 0, lack_of_fit_p = 0;
  int pure_error_dof = 0, lack_of_fit_dof = 0;

  double predict(const std::vector<double>& u) const;
  // Gradient of the prediction with respect to u.
  std::vector<double> gradient(const std::vector<double>& u) const;
  // Standard error of the predicted mean at u: residual_sd sqrt(x^T (X^T X)^-1 x).
  double prediction_se(const std::vector<double>& u) const;
};

// The model row x(u): 1, u_1..u_k, u_1^2..u_k^2, then u_i u_j for i < j.
Eigen::VectorXd quadratic_row(const std::vector<double>& u);
// "1", "u1", ..., "u1^2", ..., "u1*u2", ... with the given factor names in place of u_i.
std::vector<std::string> quadratic_term_names(const std::vector<std::string>& factors);

// Fits the surface to the runs whose response is finite. Throws clumpkit::Error, naming
// `what`, when fewer finite runs remain than coefficients or the design cannot separate them.
QuadraticSurface fit_quadratic(const std::vector<std::vector<double>>& coded, const std::vector<double>& response,
                               const std::string& what);

}  // namespace clumpkit::study
