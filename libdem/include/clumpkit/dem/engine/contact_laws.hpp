#pragma once
// Hertz-Mindlin (no slip) contact laws with restitution damping, exactly as LIGGGHTS
// `model hertz tangential history` (src/normal_model_hertz.h, tangential_model_history.h)
// and EDEM's Hertz-Mindlin (no slip); rolling friction models. Pure functions; sources and
// symbols: shared dem-force-laws.md.
#include <Eigen/Dense>

#include <cmath>
#include <numbers>

namespace clumpkit::dem {

struct ElasticProperties {
  double youngs_modulus = 0;  // Pa
  double poisson_ratio = 0;
  double shear_modulus() const { return youngs_modulus / (2 * (1 + poisson_ratio)); }
};

// E = 2 G (1 + nu)
inline double youngs_modulus(double shear_modulus, double poisson_ratio) { return 2 * shear_modulus * (1 + poisson_ratio); }

// 1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j
inline double effective_youngs(const ElasticProperties& a, const ElasticProperties& b) {
  return 1 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
              (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}

// 1/G* = 2(2 - nu_i)(1 + nu_i)/E_i + 2(2 - nu_j)(1 + nu_j)/E_j (LIGGGHTS)
inline double effective_shear(const ElasticProperties& a, const ElasticProperties& b) {
  return 1 / (2 * (2 - a.poisson_ratio) * (1 + a.poisson_ratio) / a.youngs_modulus +
              2 * (2 - b.poisson_ratio) * (1 + b.poisson_ratio) / b.youngs_modulus);
}

// 1/x* = 1/x_i + 1/x_j (radius or mass); a wall is x_j = infinity.
inline double harmonic(double a, double b) { return std::isinf(b) ? a : std::isinf(a) ? b : a * b / (a + b); }

// beta = ln e / sqrt(ln^2 e + pi^2), negative for e < 1 (0 for e = 1).
inline double damping_ratio(double restitution) {
  const double l = std::log(restitution);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

// The pair constants of one contact.
struct PairParameters {
  double youngs = 0;       // E*
  double shear = 0;        // G*
  double beta = 0;         // from the restitution
  double friction = 0;     // mu_s
  double rolling_friction = 0;  // mu_r
  double rolling_damping = 0;   // eta_r (EPSD)
};

// The geometry of one contact, computed once by the caller and handed to the laws.
struct ContactGeometry {
  double delta = 0;          // overlap
  Eigen::Vector3d n;         // unit normal, from j (or the wall) to i
  Eigen::Vector3d point;     // contact point
  double r_eff = 0, m_eff = 0;  // R*, m* (harmonic means; a wall or a fixed body: infinite)
  double r_i = 0, r_j = 0;   // sphere radii (r_j = 0 for a wall)
  Eigen::Vector3d v_rel;     // velocity of i's material point relative to j's, at the contact
};

struct NormalForce {
  double vn = 0;       // (v_i - v_j).n, the normal approach speed (negative when closing)
  double kn = 0;       // 4/3 E* sqrt(R* delta)
  double elastic = 0;  // k_n delta_n = 4/3 E* sqrt(R*) delta^(3/2)
  double total = 0;    // elastic - gamma_n v_n (not clamped: LIGGGHTS' default)
  double stiffness_t = 0;  // S_t = 8 G* sqrt(R* delta), for the tangential law
  double damping_t = 0;    // gamma_t = -2 sqrt(5/6) beta sqrt(S_t m*)
};

// Hertz normal force on i along n (n from j to i): delta overlap, vn = (v_i - v_j).n
// F_n = 4/3 E* sqrt(R* delta) delta - gamma_n vn, gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*),
// S_n = 2 E* sqrt(R* delta).
inline NormalForce hertz_normal(const PairParameters& p, const ContactGeometry& g) {
  const double vn = g.v_rel.dot(g.n);
  const double sqrtval = std::sqrt(g.r_eff * g.delta);
  const double sn = 2 * p.youngs * sqrtval, st = 8 * p.shear * sqrtval;
  const double kn = 4.0 / 3.0 * p.youngs * sqrtval;
  const double c = 2 * std::sqrt(5.0 / 6.0);
  const double gamma_n = -c * p.beta * std::sqrt(sn * g.m_eff);
  NormalForce f;
  f.vn = vn;
  f.kn = kn;
  f.elastic = kn * g.delta;
  f.total = f.elastic - gamma_n * vn;
  f.stiffness_t = st;
  f.damping_t = -c * p.beta * std::sqrt(st * g.m_eff);
  return f;
}

// Tangential history (LIGGGHTS): shear += vt dt, projected on the tangent plane; F_t = -k_t shear;
// Coulomb: if |F_t| > mu |F_n| scale to the limit and set shear = -F_t/k_t (no damping when
// slipping), else F_t -= gamma_t vt. Returns F_t; updates `shear`.
inline Eigen::Vector3d tangential_history(Eigen::Vector3d& shear, const Eigen::Vector3d& vt, const Eigen::Vector3d& n,
                                          double dt, const NormalForce& fn, double mu) {
  shear += vt * dt;
  shear -= shear.dot(n) * n;
  Eigen::Vector3d ft = -fn.stiffness_t * shear;
  const double limit = mu * std::abs(fn.total);
  if (ft.norm() > limit) {
    ft *= limit / ft.norm();
    shear = -ft / fn.stiffness_t;
  } else {
    ft -= fn.damping_t * vt;
  }
  return ft;
}

enum class RollingModel { none, standard, cdt, epsd };

inline const char* rolling_model_name(RollingModel m) {
  switch (m) {
    case RollingModel::none: return "none";
    case RollingModel::standard: return "standard";
    case RollingModel::cdt: return "cdt";
    case RollingModel::epsd: return "epsd";
  }
  return "none";
}

// EDEM standard (Sakaguchi): tau_i = -mu_r F_n R_i w_hat_i, R_i contact point to COM distance,
// w_i the body's own angular velocity.
inline Eigen::Vector3d rolling_standard(double mu_r, double fn, double lever, const Eigen::Vector3d& omega) {
  const double w = omega.norm();
  return w > 0 ? Eigen::Vector3d(-mu_r * std::abs(fn) * lever * omega / w) : Eigen::Vector3d::Zero();
}

// LIGGGHTS cdt: w_r = w_i - w_j on the tangent plane; tau_i = -mu_r k_n delta R* w_r_hat.
inline Eigen::Vector3d rolling_cdt(double mu_r, const NormalForce& fn, const ContactGeometry& g,
                                   const Eigen::Vector3d& omega_rel) {
  const Eigen::Vector3d wr = omega_rel - omega_rel.dot(g.n) * g.n;
  const double w = wr.norm();
  return w > 0 ? Eigen::Vector3d(-mu_r * fn.elastic * g.r_eff * wr / w) : Eigen::Vector3d::Zero();
}

// EPSD's rolling inertia: I_r = 1.4 (m_i R_i^2)(m_j R_j^2)/(m_i R_i^2 + m_j R_j^2); a wall
// (a_j infinite): 1.4 m_i R_i^2.
inline double epsd_rolling_inertia(double a_i, double a_j) {
  return std::isinf(a_j) ? 1.4 * a_i : 1.4 * a_i * a_j / (a_i + a_j);
}

// Ai et al. 2011 type C, elastic-plastic spring-dashpot (LIGGGHTS rolling_model_epsd.h):
// k_r = 2.25 k_n mu_r^2 R*^2 (k_n = 4/3 E* sqrt(R* delta)); M_k += k_r w_r,t dt; limited to
// mu_r R* |F_n| (no damping when fully mobilised), else the dashpot eta_r 2 sqrt(I_r k_r) w_r,t
// (mu_r, eta_r: p.rolling_friction, p.rolling_damping; I_r: epsd_rolling_inertia). Returns the
// torque on i; updates the spring torque `spring` (per contact, reset when it opens).
inline Eigen::Vector3d rolling_epsd(Eigen::Vector3d& spring, const PairParameters& p, const NormalForce& fn,
                                    const ContactGeometry& g, double inertia_r, const Eigen::Vector3d& omega_rel,
                                    double dt) {
  const double mu_r = p.rolling_friction, eta_r = p.rolling_damping;
  const Eigen::Vector3d wr = omega_rel - omega_rel.dot(g.n) * g.n;
  const double kr = 2.25 * fn.kn * mu_r * mu_r * g.r_eff * g.r_eff;
  spring -= spring.dot(g.n) * g.n;  // keep the spring torque in the tangent plane
  spring += kr * wr * dt;
  const double limit = mu_r * g.r_eff * std::abs(fn.total);
  if (spring.norm() > limit) {
    spring *= limit / spring.norm();
    return -spring;
  }
  return -(spring + eta_r * 2 * std::sqrt(inertia_r * kr) * wr);
}

// Hertz contact time of a head-on impact at speed v: T = 2.87 (m*^2 / (R* E*^2 v))^(1/5).
inline double hertz_contact_time(double m_eff, double r_eff, double youngs_eff, double v) {
  return 2.87 * std::pow(m_eff * m_eff / (r_eff * youngs_eff * youngs_eff * v), 0.2);
}

// Largest overlap of an undamped Hertz impact at speed v: (15 m* v^2 / (16 E* sqrt(R*)))^(2/5).
inline double hertz_max_overlap(double m_eff, double r_eff, double youngs_eff, double v) {
  return std::pow(15 * m_eff * v * v / (16 * youngs_eff * std::sqrt(r_eff)), 0.4);
}

}  // namespace clumpkit::dem
