#include "clumpkit/shape/sphere_union.hpp"

#include "clumpkit/error.hpp"
#include "clumpkit/progress.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <mutex>
#include <cmath>
#include <numbers>
#include <string>

namespace clumpkit::shape {
namespace {

constexpr double pi = std::numbers::pi;

// Area moments of a planar region: integrals of 1, x, y, x^2, y^2, xy; plus boundary length
// weighted by r/rho (the sphere's surface element over the slice's arc element).
struct SliceMoments {
  double a = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0, area_density = 0;
};

std::string fmt_union_task(std::size_t spheres) { return "union of " + std::to_string(spheres) + " spheres"; }

struct Disk {
  double x, y, rho, r;  // centre, slice radius, sphere radius
};

// Integrals of c^m s^n over [t0, t1] (c = cos t, s = sin t) for m + n <= 4.
struct TrigIntegrals {
  double c1, s1, c2, s2, cs, c3, s3, c2s, cs2, c4, s4, c3s, cs3, c2s2;
  TrigIntegrals(double t0, double t1) {
    const double c0 = std::cos(t0), s0 = std::sin(t0), cc = std::cos(t1), ss = std::sin(t1);
    const double dt = t1 - t0;
    const double d2 = std::sin(2 * t1) - std::sin(2 * t0), d4 = std::sin(4 * t1) - std::sin(4 * t0);
    c1 = ss - s0;
    s1 = c0 - cc;
    c2 = dt / 2 + d2 / 4;
    s2 = dt / 2 - d2 / 4;
    cs = (ss * ss - s0 * s0) / 2;
    c3 = (ss - ss * ss * ss / 3) - (s0 - s0 * s0 * s0 / 3);
    s3 = (-cc + cc * cc * cc / 3) - (-c0 + c0 * c0 * c0 / 3);
    c2s = -(cc * cc * cc - c0 * c0 * c0) / 3;
    cs2 = (ss * ss * ss - s0 * s0 * s0) / 3;
    c4 = 3 * dt / 8 + d2 / 4 + d4 / 32;
    s4 = 3 * dt / 8 - d2 / 4 + d4 / 32;
    c3s = -(std::pow(cc, 4) - std::pow(c0, 4)) / 4;
    cs3 = (std::pow(ss, 4) - std::pow(s0, 4)) / 4;
    c2s2 = dt / 8 - d4 / 32;
  }
};

// Green's theorem on the counter-clockwise arc x = a + rho c, y = b + rho s, t in [t0, t1]:
// A = ∮x dy, Sx = ∮x²/2 dy, Sy = -∮y²/2 dx, Sxx = ∮x³/3 dy, Syy = -∮y³/3 dx, Sxy = ∮x²y/2 dy.
void add_arc(SliceMoments& m, const Disk& d, double t0, double t1) {
  const TrigIntegrals t(t0, t1);
  const double a = d.x, b = d.y, p = d.rho;
  m.a += a * p * t.c1 + p * p * t.c2;
  m.sx += 0.5 * p * (a * a * t.c1 + 2 * a * p * t.c2 + p * p * t.c3);
  m.sy += 0.5 * p * (b * b * t.s1 + 2 * b * p * t.s2 + p * p * t.s3);
  m.sxx += p / 3 * (a * a * a * t.c1 + 3 * a * a * p * t.c2 + 3 * a * p * p * t.c3 + p * p * p * t.c4);
  m.syy += p / 3 * (b * b * b * t.s1 + 3 * b * b * p * t.s2 + 3 * b * p * p * t.s3 + p * p * p * t.s4);
  m.sxy += 0.5 * p *
           (a * a * b * t.c1 + a * a * p * t.cs + 2 * a * b * p * t.c2 + 2 * a * p * p * t.c2s + b * p * p * t.c3 +
            p * p * p * t.c3s);
  m.area_density += d.r * (t1 - t0);  // (r/rho) * rho dt
}

// Moments of the union of disks: each disk contributes its arcs not covered by another disk.
// The disks are sorted by x, so each meets only those within rho_i + rho_max along x (a clump of
// hundreds of spheres cuts slices of hundreds of disks, each touching a few).
SliceMoments union_of_disks(std::vector<Disk>& disks) {
  SliceMoments m;
  std::sort(disks.begin(), disks.end(), [](const Disk& a, const Disk& b) { return a.x < b.x; });
  double rho_max = 0;
  for (const Disk& d : disks) rho_max = std::max(rho_max, d.rho);
  std::vector<std::pair<double, double>> covered;
  for (std::size_t i = 0; i < disks.size(); ++i) {
    const Disk& di = disks[i];
    covered.clear();
    bool hidden = false;
    const double reach = di.rho + rho_max;
    std::size_t first = i;
    while (first > 0 && disks[first - 1].x > di.x - reach) --first;
    for (std::size_t j = first; j < disks.size() && disks[j].x < di.x + reach && !hidden; ++j) {
      if (j == i) continue;
      const Disk& dj = disks[j];
      const double dx = dj.x - di.x, dy = dj.y - di.y, d = std::hypot(dx, dy);
      if (d >= di.rho + dj.rho) continue;                 // apart
      if (d + dj.rho <= di.rho) {                         // j inside i (or equal)
        if (d + dj.rho == di.rho && d == 0 && j < i) hidden = true;  // identical: keep the lower index
        continue;
      }
      if (d + di.rho <= dj.rho) { hidden = true; break; } // i inside j
      const double phi = std::atan2(dy, dx);
      const double alpha = std::acos(std::clamp((di.rho * di.rho + d * d - dj.rho * dj.rho) / (2 * di.rho * d), -1.0, 1.0));
      double lo = phi - alpha, hi = phi + alpha;          // covered arc of i, within (-2pi, 2pi)
      if (lo < -pi) { covered.emplace_back(lo + 2 * pi, pi); lo = -pi; }
      if (hi > pi) { covered.emplace_back(-pi, hi - 2 * pi); hi = pi; }
      covered.emplace_back(lo, hi);
    }
    if (hidden) continue;
    std::sort(covered.begin(), covered.end());
    double t = -pi;
    for (const auto& [lo, hi] : covered) {
      if (lo > t) add_arc(m, di, t, lo);
      t = std::max(t, hi);
    }
    if (t < pi) add_arc(m, di, t, pi);
  }
  return m;
}

// Volume integrals: V, first moments, second moments (about the origin), area.
struct Moments3 {
  double v = 0, area = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
};

SliceMoments slice(const std::vector<Sphere>& spheres, double z, std::vector<Disk>& disks) {
  disks.clear();
  for (const auto& s : spheres) {
    const double h = z - s.centre.z(), rho2 = s.radius * s.radius - h * h;
    if (rho2 > 0) disks.push_back({s.centre.x(), s.centre.y(), std::sqrt(rho2), s.radius});
  }
  return union_of_disks(disks);
}

void accumulate(Moments3& M, const SliceMoments& s, double z, double w) {
  M.v += w * s.a;
  M.area += w * s.area_density;
  M.first += w * Eigen::Vector3d(s.sx, s.sy, z * s.a);
  Eigen::Matrix3d S;
  S << s.sxx, s.sxy, z * s.sx,  //
      s.sxy, s.syy, z * s.sy,   //
      z * s.sx, z * s.sy, z * z * s.a;
  M.second += w * S;
}

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on the Legendre recurrence).
std::vector<std::pair<double, double>> gauss_legendre(int n) {
  std::vector<std::pair<double, double>> nw(n);
  for (int i = 0; i < n; ++i) {
    double x = std::cos(pi * (i + 0.75) / (n + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    nw[i] = {x, 2 / ((1 - x * x) * dp * dp)};
  }
  return nw;
}

// Event heights: sphere poles and the z-extent of every pairwise intersection circle.
std::vector<double> breakpoints(const std::vector<Sphere>& spheres) {
  std::vector<double> z;
  for (const auto& s : spheres) {
    z.push_back(s.centre.z() - s.radius);
    z.push_back(s.centre.z() + s.radius);
  }
  for (std::size_t i = 0; i < spheres.size(); ++i)
    for (std::size_t j = i + 1; j < spheres.size(); ++j) {
      const Eigen::Vector3d d = spheres[j].centre - spheres[i].centre;
      const double dist = d.norm(), ri = spheres[i].radius, rj = spheres[j].radius;
      if (dist >= ri + rj || dist <= std::abs(ri - rj)) continue;
      const Eigen::Vector3d n = d / dist;
      const double h = (dist * dist + ri * ri - rj * rj) / (2 * dist);
      const double rc = std::sqrt(std::max(0.0, ri * ri - h * h));
      const double cz = spheres[i].centre.z() + h * n.z(), ez = rc * std::sqrt(std::max(0.0, 1 - n.z() * n.z()));
      z.push_back(cz - ez);
      z.push_back(cz + ez);
    }
  std::sort(z.begin(), z.end());
  z.erase(std::unique(z.begin(), z.end()), z.end());
  return z;
}

void add(Moments3& M, const Moments3& m) {
  M.v += m.v;
  M.area += m.area;
  M.first += m.first;
  M.second += m.second;
}

// Each event interval is split at its midpoint and each half mapped by z = z_end -+ L u^2
// (u in [0, 1]) towards its end, which turns the square-root behaviour at an event into a
// smooth integrand while keeping polynomial slices polynomial (degree 2k -> 4k+1 with dz).
// Both rules in one pass over the intervals. The intervals are independent: a large union is
// integrated on every core (each interval's moments kept apart and summed in order afterwards,
// so the result does not depend on the thread count) and reports its progress.
std::pair<Moments3, Moments3> integrate(const std::vector<Sphere>& spheres, const std::vector<double>& zs,
                                        const std::vector<std::pair<double, double>>& coarse_rule,
                                        const std::vector<std::pair<double, double>>& fine_rule) {
  const std::size_t n = zs.size() > 1 ? zs.size() - 1 : 0;
  std::vector<Moments3> coarse(n), fine(n);
  // Work ~ intervals x spheres; above ~1e6 (a few hundred spheres) it pays to share it out and to show it.
  const bool large = static_cast<double>(n) * static_cast<double>(spheres.size()) > 1e6;
  std::atomic<std::size_t> done{0};
  std::atomic<int> reported{0};
  std::mutex report_lock;
#pragma omp parallel if (large)
  {
    std::vector<Disk> disks;
    std::vector<Sphere> active;
#pragma omp for schedule(dynamic, 16)
    for (std::size_t k = 0; k < n; ++k) {
      const double z0 = zs[k], z1 = zs[k + 1], half = 0.5 * (z1 - z0);
      if (half > 0) {
        active.clear();
        for (const auto& s : spheres)
          if (s.centre.z() - s.radius < z1 && s.centre.z() + s.radius > z0) active.push_back(s);
        for (const double end : {z0, z1}) {
          const double dir = end == z0 ? 1.0 : -1.0;
          for (auto [rule, M] : {std::pair{&coarse_rule, &coarse[k]}, std::pair{&fine_rule, &fine[k]}})
            for (const auto& [x, w] : *rule) {
              const double u = 0.5 * (x + 1);  // u in [0, 1], du = dx / 2
              const double z = end + dir * half * u * u;
              accumulate(*M, slice(active, z, disks), z, w * 0.5 * 2 * half * u);
            }
        }
      }
      if (large) {
        // Under the lock, so that the reports reach the sink in increasing order (two threads
        // claiming 81 and 83 could otherwise deliver 83 first).
        const int percent = static_cast<int>(100 * (done.fetch_add(1) + 1) / n);
        if (percent > reported.load()) {
          const std::lock_guard lock(report_lock);
          if (percent > reported.load()) {
            reported.store(percent);
            report_progress(fmt_union_task(spheres.size()), percent / 100.0);
          }
        }
      }
    }
  }
  std::pair<Moments3, Moments3> M;
  for (std::size_t k = 0; k < n; ++k) {
    add(M.first, coarse[k]);
    add(M.second, fine[k]);
  }
  return M;
}

UnionProperties finish(const Moments3& M) {
  UnionProperties p;
  p.volume = M.v;
  p.area = M.area;
  p.centroid = M.first / M.v;
  const Eigen::Matrix3d C = M.second - M.v * p.centroid * p.centroid.transpose();
  p.inertia = C.trace() * Eigen::Matrix3d::Identity() - C;
  return p;
}

void check_spheres(const std::vector<Sphere>& spheres) {
  if (spheres.empty()) throw Error("a clump needs at least one sphere");
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const auto& s = spheres[i];
    if (!s.centre.allFinite() || !std::isfinite(s.radius))
      throw Error("sphere " + std::to_string(i) + " has a non-finite centre or radius");
    if (!(s.radius > 0)) throw Error("sphere " + std::to_string(i) + " has a radius that is not positive");
  }
}

}  // namespace

UnionProperties union_properties(const std::vector<Sphere>& spheres) {
  check_spheres(spheres);
  static const auto coarse_rule = gauss_legendre(5);  // exact to degree 9
  static const auto fine_rule = gauss_legendre(6);    // exact to degree 11
  // Work relative to the first centre, so round-off does not grow with the offset.
  std::vector<Sphere> local = spheres;
  const Eigen::Vector3d o = spheres.front().centre;
  for (auto& s : local) s.centre -= o;
  const auto zs = breakpoints(local);
  const auto [coarse_moments, fine_moments] = integrate(local, zs, coarse_rule, fine_rule);
  const UnionProperties coarse = finish(coarse_moments);
  UnionProperties fine = finish(fine_moments);
  const double dv = std::abs(fine.volume - coarse.volume) / fine.volume;
  const double di = (fine.inertia - coarse.inertia).norm() / fine.inertia.norm();
  const double r_eq = std::cbrt(3 * fine.volume / (4 * pi));
  const double dc = (fine.centroid - coarse.centroid).norm() / r_eq;
  fine.relative_error = std::max({dv, di, dc, 1e-12});
  fine.centroid += o;
  return fine;
}

UnionProperties sum_of_spheres_properties(const std::vector<Sphere>& spheres) {
  check_spheres(spheres);
  UnionProperties p;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  for (const auto& s : spheres) {
    const double v = 4.0 / 3 * pi * std::pow(s.radius, 3);
    p.volume += v;
    p.area += 4 * pi * s.radius * s.radius;
    first += v * s.centre;
  }
  p.centroid = first / p.volume;
  p.inertia.setZero();
  for (const auto& s : spheres) {
    const double v = 4.0 / 3 * pi * std::pow(s.radius, 3);
    const Eigen::Vector3d d = s.centre - p.centroid;
    p.inertia += 0.4 * v * s.radius * s.radius * Eigen::Matrix3d::Identity() +
                 v * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  return p;
}

std::vector<std::pair<double, double>> union_chords(const std::vector<Sphere>& spheres, double y, double z) {
  std::vector<std::pair<double, double>> chords;
  for (const auto& s : spheres) {
    const double dy = y - s.centre.y(), dz = z - s.centre.z(), h2 = s.radius * s.radius - dy * dy - dz * dz;
    if (h2 > 0) chords.emplace_back(s.centre.x() - std::sqrt(h2), s.centre.x() + std::sqrt(h2));
  }
  std::sort(chords.begin(), chords.end());
  std::vector<std::pair<double, double>> merged;
  for (const auto& c : chords) {
    if (!merged.empty() && c.first <= merged.back().second) merged.back().second = std::max(merged.back().second, c.second);
    else merged.push_back(c);
  }
  return merged;
}

}  // namespace clumpkit::shape
