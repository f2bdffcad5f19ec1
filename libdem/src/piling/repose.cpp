#include "clumpkit/dem/piling/repose.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

namespace clumpkit::dem {

std::vector<SurfacePoint> surface_profile(const std::vector<Eigen::Vector4d>& spheres, double x0, double x1, double bin,
                                          double z_lo, double z_hi) {
  const int nbins = std::max(1, static_cast<int>(std::floor((x1 - x0) / bin)));
  const double width = (x1 - x0) / nbins;
  std::vector<SurfacePoint> top(nbins, {0, -INFINITY});
  for (const auto& s : spheres) {
    if (s[0] < x0 || s[0] >= x1 || s[2] < z_lo || s[2] >= z_hi) continue;
    const int k = std::min(nbins - 1, static_cast<int>((s[0] - x0) / width));
    if (s[2] + s[3] > top[k].z) top[k] = {s[0], s[2] + s[3]};
  }
  std::vector<SurfacePoint> out;
  for (const auto& p : top)
    if (std::isfinite(p.z)) out.push_back(p);
  return out;
}

namespace {

// The profile's heights after a 3-bin running median: one seed standing up (or one missing)
// does not move the crest or the toe.
std::vector<double> median3(const std::vector<SurfacePoint>& p) {
  std::vector<double> m(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (k == 0 || k + 1 == p.size()) {
      m[k] = p[k].z;
      continue;
    }
    double a = p[k - 1].z, b = p[k].z, c = p[k + 1].z;
    m[k] = std::max(std::min(a, b), std::min(std::max(a, b), c));
  }
  return m;
}

}  // namespace

double profile_base(const std::vector<SurfacePoint>& profile, double fallback) {
  if (profile.empty()) return fallback;
  const auto smooth = median3(profile);
  return *std::min_element(smooth.begin(), smooth.end());
}

SlopeFit fit_slope(const std::vector<SurfacePoint>& profile, double base, double trim) {
  SlopeFit f;
  if (profile.empty()) return f;
  const auto smooth = median3(profile);
  const double top = std::max(base, *std::max_element(smooth.begin(), smooth.end()));
  const double lo = base + trim * (top - base), hi = top - trim * (top - base);
  // Every bin inside the band, wherever it lies: a seed standing on the slope, a dip or a
  // plateau does not end the fit early.
  for (const auto& p : profile)
    if (p.z >= lo && p.z <= hi) f.used.push_back(p);
  f.points = static_cast<int>(f.used.size());
  if (f.points < 3) return f;
  f.x_from = f.used.front().x, f.x_to = f.used.back().x;
  // z = a + b x: b = S_xz / S_xx, a = mean z - b mean x; R^2 = 1 - SS_res / SS_tot.
  double mx = 0, mz = 0;
  for (const auto& p : f.used) mx += p.x / f.points, mz += p.z / f.points;
  double sxx = 0, sxz = 0, szz = 0;
  for (const auto& p : f.used) sxx += (p.x - mx) * (p.x - mx), sxz += (p.x - mx) * (p.z - mz), szz += (p.z - mz) * (p.z - mz);
  if (!(sxx > 0)) return f;
  f.slope = sxz / sxx;
  f.intercept = mz - f.slope * mx;
  double ss_res = 0;
  for (const auto& p : f.used) ss_res += std::pow(p.z - (f.intercept + f.slope * p.x), 2);
  f.r2 = szz > 0 ? 1 - ss_res / szz : 1;
  f.slope_se = std::sqrt(ss_res / (f.points - 2) / sxx);                           // se(b) = sqrt(s^2 / S_xx)
  f.angle_deg = std::atan(std::abs(f.slope)) * 180 / std::numbers::pi;             // theta = atan |b|
  f.angle_se_deg = f.slope_se / (1 + f.slope * f.slope) * 180 / std::numbers::pi;  // d theta / d b = 1 / (1 + b^2)
  return f;
}

RestingSpheres resting_spheres(const std::vector<SeedSphere>& state, double max_speed) {
  std::map<long, double> fastest;
  for (const auto& s : state) {
    double& v = fastest[s.body];
    v = std::max(v, s.speed);
  }
  RestingSpheres r;
  r.seeds = static_cast<int>(fastest.size());
  for (const auto& [body, v] : fastest) r.moving += v > max_speed;
  r.spheres.reserve(state.size());
  for (const auto& s : state)
    if (fastest[s.body] <= max_speed) r.spheres.push_back(s.xyzr);
  return r;
}

}  // namespace clumpkit::dem
