#include "fit_objective.hpp"

#include <algorithm>
#include <cmath>

namespace clumpkit::shape::fit {
namespace {

// Soft ball: s(u) = quintic smoothstep of t = (u + 1)/2, u = (r - |p - c|)/eps: exactly 0
// beyond r + eps, exactly 1 within r - eps, C^2 in between; ds/du = 15 t^2 (1 - t)^2.
double smoothstep(double t) { return t * t * t * (t * (6 * t - 15) + 10); }
double smoothstep_slope(double t) { return 15 * t * t * (1 - t) * (1 - t); }
constexpr std::size_t chunk = 512;   // samples per work unit; partial sums are added in chunk order

// One sphere's contribution at a sample, kept from pass 1 for the gradient in pass 2.
struct Touch {
  unsigned sphere;
  float slope;    // ds/du / (1 - s): the log-derivative of the survival
};

// Per-chunk partial sums, added in chunk order. (The chunks were run on OpenMP threads with
// this fixed-order reduction; on this 2-core machine two threads were slower than one,
// 3.9 s against 3.4 s for a 28-sphere sesame fit, so the loops now run serially.)
struct Partial {
  double volume = 0, vc = 0;
  Eigen::Matrix3d ic = Eigen::Matrix3d::Zero();
  std::vector<double> grad;
  double waviness = 0;
};

int cell_index(const ObjectiveData& d, const Eigen::Vector3i& c) {
  return (c.z() * d.grid_dims.y() + c.y()) * d.grid_dims.x() + c.x();
}

Eigen::Vector3i cell_coords(const ObjectiveData& d, const Eigen::Vector3d& p) {
  Eigen::Vector3i c;
  for (int a = 0; a < 3; ++a)
    c[a] = std::clamp(static_cast<int>(std::floor((p[a] - d.grid_origin[a]) / d.grid_cell)), 0, d.grid_dims[a] - 1);
  return c;
}

}  // namespace

void build_sample_grid(ObjectiveData& d, double cell) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& p : d.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  d.grid_origin = lo;
  d.grid_cell = cell;
  for (int a = 0; a < 3; ++a) d.grid_dims[a] = std::max(1, static_cast<int>(std::ceil((hi[a] - lo[a]) / cell)));
  std::vector<std::size_t> order(d.points.size());
  std::vector<int> cells(d.points.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k, cells[k] = cell_index(d, cell_coords(d, d.points[k]));
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cells[a] < cells[b]; });
  std::vector<Eigen::Vector3d> points;
  std::vector<double> label;
  d.cell_of.clear();
  for (std::size_t k : order) points.push_back(d.points[k]), label.push_back(d.label[k]), d.cell_of.push_back(cells[k]);
  d.points = std::move(points);
  d.label = std::move(label);
}

namespace {

// The soft balls of a layout x = (c_i, r_i): each ball's reach (r + eps)^2 and core (r - eps)^2
// (-1 when r <= eps), and the spheres whose soft edge can reach each grid cell, ascending.
struct SoftBalls {
  std::vector<double> reach2, core2;
  std::vector<std::vector<unsigned>> near;
};

SoftBalls soft_balls(const ObjectiveData& d, double eps, const std::vector<double>& x) {
  const std::size_t n = x.size() / 4;
  SoftBalls b;
  b.reach2.resize(n), b.core2.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    b.reach2[i] = std::pow(std::max(0.0, x[4 * i + 3] + eps), 2);
    b.core2[i] = x[4 * i + 3] > eps ? std::pow(x[4 * i + 3] - eps, 2) : -1.0;
  }
  b.near.resize(static_cast<std::size_t>(d.grid_dims.prod()));
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d c(x[4 * i], x[4 * i + 1], x[4 * i + 2]);
    const double reach = std::max(0.0, x[4 * i + 3] + eps);
    const Eigen::Vector3i lo = cell_coords(d, c - Eigen::Vector3d::Constant(reach));
    const Eigen::Vector3i hi = cell_coords(d, c + Eigen::Vector3d::Constant(reach));
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int xx = lo.x(); xx <= hi.x(); ++xx) b.near[cell_index(d, {xx, y, z})].push_back(static_cast<unsigned>(i));
  }
  return b;
}

// Pass 1's record: per chunk its partial sums and the touches of its samples (start[c][k - k0]
// the first of sample k's), and every sample's survival 1 - o.
struct Occupancy {
  std::vector<Partial> part;
  std::vector<double> survival;
  std::vector<std::vector<Touch>> touches;
  std::vector<std::vector<unsigned>> start;
};

// Pass 1: occupancy, volume mismatch, and the clump's second moments about ref_centre.
Occupancy occupancy_pass(const ObjectiveData& d, double eps, const std::vector<double>& x, const SoftBalls& balls) {
  const std::size_t K = d.points.size(), chunks = (K + chunk - 1) / chunk;
  const double inv_eps = 1 / eps;
  Occupancy occ;
  occ.part.resize(chunks), occ.survival.resize(K), occ.touches.resize(chunks), occ.start.resize(chunks);
  for (std::size_t c = 0; c < chunks; ++c) {
    Partial& P = occ.part[c];
    auto& T = occ.touches[c];
    auto& S = occ.start[c];
    const std::size_t k1 = std::min(K, (c + 1) * chunk);
    for (std::size_t k = c * chunk; k < k1; ++k) {
      const Eigen::Vector3d& p = d.points[k];
      S.push_back(static_cast<unsigned>(T.size()));
      double surv = 1;
      for (const unsigned i : balls.near[d.cell_of[k]]) {
        const double dx = p.x() - x[4 * i], dy = p.y() - x[4 * i + 1], dz = p.z() - x[4 * i + 2];
        const double q2 = dx * dx + dy * dy + dz * dz;
        if (q2 >= balls.reach2[i]) continue;
        if (q2 <= balls.core2[i]) {  // fully inside this ball: covered, no gradient from anyone
          surv = 0;
          break;
        }
        const double t = 0.5 * ((x[4 * i + 3] - std::sqrt(q2)) * inv_eps + 1);
        const double si = smoothstep(t);
        if (si >= 1) {
          surv = 0;
          break;
        }
        surv *= 1 - si;
        T.push_back({static_cast<unsigned>(i), static_cast<float>(smoothstep_slope(t) / (1 - si))});
      }
      occ.survival[k] = surv;
      const double o = 1 - surv;
      P.volume += (o - d.label[k]) * (o - d.label[k]);
      if (d.inertia_weight > 0) {
        const Eigen::Vector3d r = p - d.ref_centre;
        P.vc += o;
        P.ic += o * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
      }
    }
    S.push_back(static_cast<unsigned>(T.size()));
  }
  return occ;
}

// The inertia term ||G_C - G_T||^2 / ||G_T||^2 with G = I / V (mass-normalised; the cell volume
// cancels in G), and what its gradient needs: dE/dG, sum(dE/dG . G), tr dE/dG, sum(o).
struct InertiaTerm {
  double value = 0, vc = 0, dEdG_G = 0, dEdG_tr = 0;
  Eigen::Matrix3d dEdG = Eigen::Matrix3d::Zero();
  bool on = false;
};

InertiaTerm inertia_term(const ObjectiveData& d, double vc, const Eigen::Matrix3d& ic) {
  InertiaTerm in;
  in.vc = vc;
  Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
  in.on = d.inertia_weight > 0 && vc > 0;
  if (in.on) {
    G = ic / vc;
    const double norm2 = d.target_gyration.squaredNorm();
    in.value = d.inertia_weight * (G - d.target_gyration).squaredNorm() / norm2;
    in.dEdG = 2 * d.inertia_weight * (G - d.target_gyration) / norm2;
  }
  in.dEdG_G = (in.dEdG.array() * G.array()).sum(), in.dEdG_tr = in.dEdG.trace();
  return in;
}

// Pass 2: dE/do_k, do_k/du_ik = (1 - o_k) s'/(1 - s), du/dr = 1/eps, du/dc = (p - c)/(|p - c| eps);
// into each chunk's partial gradient.
void occupancy_gradient(const ObjectiveData& d, double eps, const std::vector<double>& x, const InertiaTerm& in, Occupancy& occ) {
  const std::size_t K = d.points.size();
  const double inv_eps = 1 / eps, w = d.cell_volume;
  for (std::size_t c = 0; c < occ.part.size(); ++c) {
    Partial& P = occ.part[c];
    P.grad.assign(x.size(), 0.0);
    const std::size_t k0 = c * chunk, k1 = std::min(K, (c + 1) * chunk);
    for (std::size_t k = k0; k < k1; ++k) {
      const Eigen::Vector3d& p = d.points[k];
      const double o = 1 - occ.survival[k];
      double dEdo = 2 * w * (o - d.label[k]) / d.target_volume;
      if (in.on) {
        const Eigen::Vector3d r = p - d.ref_centre;  // dG/do_k = (Q_k - G)/sum(o), Q = |r|^2 1 - r r^T
        dEdo += (in.dEdG_tr * r.squaredNorm() - r.dot(in.dEdG * r) - in.dEdG_G) / in.vc;
      }
      const double scale = dEdo * occ.survival[k] * inv_eps;
      if (scale == 0) continue;  // covered for certain, or exactly matched
      for (unsigned t = occ.start[c][k - k0]; t < occ.start[c][k - k0 + 1]; ++t) {
        const Touch& touch = occ.touches[c][t];
        const std::size_t i = touch.sphere;
        const double dx = p.x() - x[4 * i], dy = p.y() - x[4 * i + 1], dz = p.z() - x[4 * i + 2];
        const double q = std::sqrt(dx * dx + dy * dy + dz * dz);
        const double g = scale * touch.slope;
        P.grad[4 * i + 3] += g;
        if (q > 0) {
          P.grad[4 * i] += g * dx / q;
          P.grad[4 * i + 1] += g * dy / q;
          P.grad[4 * i + 2] += g * dz / q;
        }
      }
    }
  }
}

// Waviness: mean d(q)^2 / r_eq^2, d the soft-min of |q - c_i| - r_i at temperature tau = h/2
// (h the sample spacing): spheres more than 20 tau farther than the nearest add nothing. Per
// chunk of surface samples, with its partial gradient when `with_grad`.
std::vector<Partial> waviness_term(const ObjectiveData& d, const std::vector<double>& x, bool with_grad) {
  const std::size_t n = x.size() / 4;
  const double tau = 0.5 * std::cbrt(d.cell_volume), inv_tau = 1 / tau;
  const std::size_t M = d.surface.size();
  const std::size_t schunks = (M + chunk - 1) / chunk;
  std::vector<Partial> wpart(d.waviness_weight > 0 ? schunks : 0);
  for (std::size_t c = 0; c < wpart.size(); ++c) {
    Partial& P = wpart[c];
    if (with_grad) P.grad.assign(x.size(), 0.0);
    const double coef = d.waviness_weight / (M * d.r_eq * d.r_eq);
    std::vector<double> e(n), dist(n);
    for (std::size_t s = c * chunk; s < std::min(M, (c + 1) * chunk); ++s) {
      const Eigen::Vector3d& q = d.surface[s];
      double m = 1e300;
      for (std::size_t i = 0; i < n; ++i) {
        dist[i] = std::sqrt(std::pow(q.x() - x[4 * i], 2) + std::pow(q.y() - x[4 * i + 1], 2) +
                            std::pow(q.z() - x[4 * i + 2], 2));
        e[i] = dist[i] - x[4 * i + 3];
        m = std::min(m, e[i]);
      }
      double Z = 0;
      for (std::size_t i = 0; i < n; ++i) Z += (e[i] - m) * inv_tau < 20 ? std::exp(-(e[i] - m) * inv_tau) : 0.0;
      const double dq = m - tau * std::log(Z);
      P.waviness += coef * dq * dq;
      if (!with_grad) continue;
      const double dEdd = 2 * coef * dq;
      for (std::size_t i = 0; i < n; ++i) {
        if ((e[i] - m) * inv_tau >= 20) continue;
        const double g = dEdd * std::exp(-(e[i] - m) * inv_tau) / Z;  // dd/de_i = softmax weight
        P.grad[4 * i + 3] -= g;                                     // de/dr = -1
        if (dist[i] > 0)                                            // de/dc = -(q - c)/|q - c|
          for (int a = 0; a < 3; ++a) P.grad[4 * i + a] -= g * (q[a] - x[4 * i + a]) / dist[i];
      }
    }
  }
  return wpart;
}

}  // namespace

// Occupancy o = 1 - prod_i (1 - s(u_i)) (independent soft balls), so
// do/du_i = (1 - o) s'(u_i) / (1 - s(u_i)). Partial sums are added in chunk order.
ObjectiveTerms evaluate_objective(const ObjectiveData& d, double eps, const std::vector<double>& x, double* grad) {
  Occupancy occ = occupancy_pass(d, eps, x, soft_balls(d, eps, x));
  ObjectiveTerms terms;
  double vc = 0;
  Eigen::Matrix3d ic = Eigen::Matrix3d::Zero();
  for (const auto& P : occ.part) terms.volume += P.volume, vc += P.vc, ic += P.ic;
  terms.volume *= d.cell_volume / d.target_volume;
  const InertiaTerm in = inertia_term(d, vc, ic);
  terms.inertia = in.value;
  if (grad) occupancy_gradient(d, eps, x, in, occ);
  std::vector<Partial> wpart = waviness_term(d, x, grad != nullptr);
  for (const auto& P : wpart) terms.waviness += P.waviness;
  if (grad) {
    std::fill(grad, grad + x.size(), 0.0);
    for (const auto* parts : {&occ.part, &wpart})
      for (const auto& P : *parts)
        for (std::size_t j = 0; j < P.grad.size(); ++j) grad[j] += P.grad[j];
  }
  return terms;
}

}  // namespace clumpkit::shape::fit
