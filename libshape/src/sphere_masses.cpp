#include "clumpkit/shape/sphere_masses.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>

namespace clumpkit::shape {

std::string to_string(MassMatch match) {
  switch (match) {
    case MassMatch::mass: return "mass";
    case MassMatch::centre: return "mass and centre of mass";
    case MassMatch::axes: return "mass, centre of mass and principal axes";
    case MassMatch::inertia: return "mass, centre of mass and inertia tensor";
  }
  return "?";
}

namespace {

constexpr double floor_fraction = 1e-3;  // no sphere lighter than this share of its volume weight
constexpr double tolerance = 1e-10;      // relative residual of every condition

// Rows of A m = b, each scaled to be dimensionless: the mass (1), the first moments (3), the
// products of inertia (3), the moments of inertia (3) of balls of mass m_i at x_i, radius r_i.
struct Conditions {
  Eigen::MatrixXd a;
  Eigen::VectorXd b;
};

// All ten rows; a level of MassMatch keeps the first 1, 4, 7 or 10 of them.
Conditions conditions(const std::vector<Sphere>& spheres, double mass, const Eigen::Matrix3d& inertia) {
  const double length = std::sqrt(std::max(inertia.trace() / mass, 1e-300));  // radius of gyration scale
  const double moment = mass * length * length;
  const auto n = static_cast<Eigen::Index>(spheres.size());
  Conditions c{Eigen::MatrixXd::Zero(10, n), Eigen::VectorXd::Zero(10)};
  const int off[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d x = spheres[static_cast<std::size_t>(i)].centre;
    const double r = spheres[static_cast<std::size_t>(i)].radius;
    c.a(0, i) = 1 / mass;
    for (int k = 0; k < 3; ++k) {
      c.a(1 + k, i) = x(k) / (mass * length);
      c.a(4 + k, i) = -x(off[k][0]) * x(off[k][1]) / moment;                // I_ab = -sum m x_a x_b
      c.a(7 + k, i) = (0.4 * r * r + x.squaredNorm() - x(k) * x(k)) / moment;  // I_aa = sum m (2/5 r^2 + |x|^2 - x_a^2)
    }
  }
  c.b(0) = 1;
  for (int k = 0; k < 3; ++k) {
    c.b(4 + k) = inertia(off[k][0], off[k][1]) / moment;
    c.b(7 + k) = inertia(k, k) / moment;
  }
  return c;
}

// The masses closest to w that meet the conditions, with the masses flagged in `held` at their
// floor: the weighted minimum-norm step on the rest. Empty when one of them falls below its floor
// or the conditions cannot be met.
std::vector<double> project(const Conditions& c, const Eigen::VectorXd& w, const std::vector<bool>& held) {
  const Eigen::Index n = w.size();
  Eigen::VectorXd m = w;
  Eigen::VectorXd rhs = c.b;
  std::vector<Eigen::Index> free;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (held[static_cast<std::size_t>(i)]) {
      m(i) = floor_fraction * w(i);
      rhs -= c.a.col(i) * m(i);
    } else {
      free.push_back(i);
    }
  }
  if (free.empty()) return {};
  Eigen::MatrixXd as(c.a.rows(), static_cast<Eigen::Index>(free.size()));  // A W^(1/2) on the free masses
  Eigen::VectorXd root_w(static_cast<Eigen::Index>(free.size()));
  for (std::size_t j = 0; j < free.size(); ++j) {
    root_w(static_cast<Eigen::Index>(j)) = std::sqrt(w(free[j]));
    as.col(static_cast<Eigen::Index>(j)) = c.a.col(free[j]) * root_w(static_cast<Eigen::Index>(j));
  }
  const Eigen::VectorXd z = as.completeOrthogonalDecomposition().solve(rhs - as * root_w);
  for (std::size_t j = 0; j < free.size(); ++j) {
    const Eigen::Index i = free[j];
    m(i) = w(i) + root_w(static_cast<Eigen::Index>(j)) * z(static_cast<Eigen::Index>(j));
    if (m(i) < floor_fraction * w(i) * (1 - 1e-9)) return {};
  }
  if ((c.a * m - c.b).cwiseAbs().maxCoeff() > tolerance) return {};
  return {m.data(), m.data() + n};
}

struct Problem {
  const Conditions* c;
  const Eigen::VectorXd* w;
};

// sum w_i (u_i - 1)^2 / M in u_i = m_i / w_i, and its gradient.
double distance(unsigned n, const double* u, double* grad, void* data) {
  const auto& w = *static_cast<const Problem*>(data)->w;
  double f = 0;
  for (unsigned i = 0; i < n; ++i) {
    f += w(i) * (u[i] - 1) * (u[i] - 1);
    if (grad) grad[i] = 2 * w(i) * (u[i] - 1);
  }
  return f / w.sum();
}

// A diag(w) u - b = 0, and its Jacobian (row-major, m x n).
void moment_conditions(unsigned m, double* result, unsigned n, const double* u, double* grad, void* data) {
  const auto& p = *static_cast<const Problem*>(data);
  for (unsigned r = 0; r < m; ++r) {
    double v = -p.c->b(r);
    for (unsigned i = 0; i < n; ++i) {
      const double a = p.c->a(r, i) * (*p.w)(i);
      v += a * u[i];
      if (grad) grad[r * n + i] = a;
    }
    result[r] = v;
  }
}

// Which masses sit at their floor in the closest solution with bounds, by SLSQP (NLopt).
std::vector<bool> floor_set(const Conditions& c, const Eigen::VectorXd& w) {
  const auto n = static_cast<unsigned>(w.size());
  const auto rows = static_cast<unsigned>(c.a.rows());
  Problem p{&c, &w};
  std::vector<double> u(n, 1.0), lower(n, floor_fraction), tol(rows, 1e-13);
  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, n);
  nlopt_set_lower_bounds(opt, lower.data());
  nlopt_set_min_objective(opt, distance, &p);
  nlopt_add_equality_mconstraint(opt, rows, moment_conditions, &p, tol.data());
  nlopt_set_xtol_rel(opt, 1e-12);
  nlopt_set_maxeval(opt, 2000);
  double f = 0;
  const nlopt_result status = nlopt_optimize(opt, u.data(), &f);
  nlopt_destroy(opt);
  std::vector<bool> held(n, false);
  if (status < 0) return held;
  for (unsigned i = 0; i < n; ++i) held[i] = u[i] < floor_fraction * (1 + 1e-6);
  return held;
}

// The masses closest to w meeting the conditions with every mass at or above its floor, or empty.
std::vector<double> solve(const Conditions& c, const Eigen::VectorXd& w) {
  std::vector<double> m = project(c, w, std::vector<bool>(static_cast<std::size_t>(w.size()), false));
  if (m.empty()) m = project(c, w, floor_set(c, w));
  return m;
}

}  // namespace

SphereMasses equivalent_sphere_masses(const std::vector<Sphere>& spheres, double mass, const Eigen::Matrix3d& inertia) {
  const auto n = static_cast<Eigen::Index>(spheres.size());
  Eigen::VectorXd w(n);  // m_i = M r_i^3 / sum r^3: what the spheres' volumes alone give
  double sum = 0;
  for (const auto& s : spheres) sum += std::pow(s.radius, 3);
  for (Eigen::Index i = 0; i < n; ++i) w(i) = mass * std::pow(spheres[static_cast<std::size_t>(i)].radius, 3) / sum;
  const Conditions all = conditions(spheres, mass, inertia);
  const std::pair<MassMatch, int> levels[] = {{MassMatch::inertia, 10}, {MassMatch::axes, 7}, {MassMatch::centre, 4}};
  for (const auto& [match, rows] : levels) {
    std::vector<double> m = solve({all.a.topRows(rows), all.b.head(rows)}, w);
    if (!m.empty()) return {std::move(m), match};
  }
  return {{w.data(), w.data() + n}, MassMatch::mass};
}

}  // namespace clumpkit::shape
