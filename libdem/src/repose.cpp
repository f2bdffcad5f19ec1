#include "clumpkit/dem/repose.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace clumpkit::dem {

std::vector<SurfacePoint> surface_profile(const std::vector<Eigen::Vector4d>& spheres, double x0, double x1, double bin,
                                          double z_lo, double z_hi) {
  const int nbins = std::max(1, static_cast<int>(std::floor((x1 - x0) / bin)));
  std::vector<double> top(nbins, -INFINITY);
  for (const auto& s : spheres) {
    if (s[0] < x0 || s[0] >= x1 || s[2] < z_lo || s[2] >= z_hi) continue;
    const int k = std::min(nbins - 1, static_cast<int>((s[0] - x0) / bin));
    top[k] = std::max(top[k], s[2] + s[3]);
  }
  std::vector<SurfacePoint> out;
  const double width = (x1 - x0) / nbins;
  for (int k = 0; k < nbins; ++k)
    if (std::isfinite(top[k])) out.push_back({x0 + (k + 0.5) * width, top[k]});
  return out;
}

SlopeFit fit_slope(const std::vector<SurfacePoint>& profile, double base, double trim) {
  SlopeFit f;
  if (profile.empty()) return f;
  std::size_t toe = 0, crest = 0;
  for (std::size_t k = 0; k < profile.size(); ++k) {
    if (profile[k].z < profile[toe].z) toe = k;
    if (profile[k].z > profile[crest].z) crest = k;
  }
  const double top = std::max(base, profile[crest].z);
  const double lo = base + trim * (top - base), hi = top - trim * (top - base);
  // From the toe towards the crest, up to the first bin above the band: a plateau beyond it
  // (the crest) and its noise stay out.
  const long step = crest >= toe ? 1 : -1;
  for (long k = static_cast<long>(toe); k >= 0 && k < static_cast<long>(profile.size()); k += step) {
    const SurfacePoint& p = profile[k];
    if (p.z > hi) break;
    if (p.z >= lo) f.used.push_back(p);
  }
  if (step < 0) std::reverse(f.used.begin(), f.used.end());
  f.points = static_cast<int>(f.used.size());
  if (f.points < 3) return f;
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
  f.angle_deg = std::atan(std::abs(f.slope)) * 180 / std::numbers::pi;
  return f;
}

}  // namespace clumpkit::dem
