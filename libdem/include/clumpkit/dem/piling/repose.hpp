#pragma once
// Angle of repose from a pile's free surface: the highest sphere top per bin along x, then a
// least-squares line through every bin between the toe and the crest whose height lies in a
// band of the toe-to-crest height (dem-force-laws.md, "surface-particle regression").
#include <Eigen/Dense>

#include <cmath>
#include <vector>

namespace clumpkit::dem {

struct SurfacePoint {
  double x = 0, z = 0;  // bin centre, highest sphere top in it (m)
};

struct SlopeFit {
  double angle_deg = NAN;     // atan |slope|
  double angle_se_deg = NAN;  // standard error of the angle: se(b) / (1 + b^2), in degrees
  double slope = NAN, intercept = NAN, r2 = NAN;
  double slope_se = NAN;      // sqrt(SS_res / (n - 2) / S_xx)
  double x_from = NAN, x_to = NAN;  // the fitted x-range (bin centres, m)
  int points = 0;                   // bins in the fit
  std::vector<SurfacePoint> used;   // those bins
};

// Spheres as (x, y, z, r). In each bin of [x0, x1), the highest top z + r of the spheres with
// centre x in the bin and centre z in [z_lo, z_hi), at that sphere's x (not the bin centre: on
// a slope the highest sphere sits at the bin's uphill side); empty bins are left out.
std::vector<SurfacePoint> surface_profile(const std::vector<Eigen::Vector4d>& spheres, double x0, double x1, double bin,
                                          double z_lo, double z_hi);

// Least-squares line z = a + b x through every bin whose height lies in the band
// [base + trim h, top - trim h], h = top - base, top the crest: the highest bin of the profile
// after a 3-bin running median (so one seed standing up does not move it). The crest plateau,
// the toe layer and a seed standing on the slope do not end the fit early. Fewer than 3 bins:
// angle NaN.
SlopeFit fit_slope(const std::vector<SurfacePoint>& profile, double base, double trim = 0.2);

// The toe's height: the lowest bin of the profile after the same running median (`fallback`
// for an empty profile).
double profile_base(const std::vector<SurfacePoint>& profile, double fallback);

// A sphere of a seed as an engine's final state gives it: (x, y, z, r), the seed (body) it
// belongs to and the sphere's speed (m/s; 0 when the state has no velocities).
struct SeedSphere {
  Eigen::Vector4d xyzr;
  long body = 0;
  double speed = 0;
};

// The spheres of the seeds at rest: a seed whose fastest sphere moves faster than max_speed
// is left out whole (it is falling or rolling, not part of the surface).
struct RestingSpheres {
  std::vector<Eigen::Vector4d> spheres;
  int seeds = 0, moving = 0;  // seeds in the state, seeds left out
};
RestingSpheres resting_spheres(const std::vector<SeedSphere>& state, double max_speed);

}  // namespace clumpkit::dem
