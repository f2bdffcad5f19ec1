#pragma once
// Angle of repose from a pile's free surface: the highest sphere top per bin along x, then a
// least-squares line through the bins between the toe and the crest (dem-force-laws.md,
// "surface-particle regression").
#include <Eigen/Dense>

#include <vector>

namespace clumpkit::dem {

struct SurfacePoint {
  double x = 0, z = 0;  // bin centre, highest sphere top in it (m)
};

struct SlopeFit {
  double angle_deg = NAN;  // atan |slope|
  double slope = NAN, intercept = NAN, r2 = NAN;
  int points = 0;                   // bins in the fit
  std::vector<SurfacePoint> used;   // those bins
};

// Spheres as (x, y, z, r). The highest top z + r of the spheres with centre x in each bin of
// [x0, x1) and centre z in [z_lo, z_hi); empty bins are left out.
std::vector<SurfacePoint> surface_profile(const std::vector<Eigen::Vector4d>& spheres, double x0, double x1, double bin,
                                          double z_lo, double z_hi);

// Least-squares line through the bins from the toe (lowest bin) towards the crest (highest),
// up to the first bin above the band [base + trim (top - base), top - trim (top - base)],
// keeping those inside the band: the crest, any plateau beyond it and the toe are left out.
// Fewer than 3 bins: angle NaN (a cliff, or too few bins).
SlopeFit fit_slope(const std::vector<SurfacePoint>& profile, double base, double trim = 0.2);

}  // namespace clumpkit::dem
