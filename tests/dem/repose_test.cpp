// The angle measurement against closed forms: straight slopes of known angle, with a crest
// plateau and a toe, must come back exactly; a built heap in the paper's box gives its angles.
#include "clumpkit/dem/piling/piling.hpp"
#include "clumpkit/dem/piling/piling_readout.hpp"
#include "clumpkit/dem/piling/repose.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace clumpkit::dem;

namespace {
double rad(double deg) { return deg * std::numbers::pi / 180; }
}  // namespace

TEST(Repose, StraightSlopeBetweenPlateauAndToeComesBackExactly) {
  for (double angle : {25.0, 41.1, 46.8, 60.0}) {
    std::vector<SurfacePoint> p;
    for (int k = 0; k < 40; ++k) {
      const double x = 1e-3 * k;
      double z = 0.03 - std::tan(rad(angle)) * (x - 0.01);  // slope from x = 10 mm
      z = std::clamp(z, 0.0, 0.03);                         // crest plateau, then the toe on the floor
      p.push_back({x, z});
    }
    const SlopeFit f = fit_slope(p, 0);
    ASSERT_GE(f.points, 3);
    EXPECT_NEAR(f.angle_deg, angle, 1e-9);
    EXPECT_NEAR(f.r2, 1, 1e-12);
    for (const auto& u : f.used) EXPECT_TRUE(u.z > 0.006 - 1e-12 && u.z < 0.024 + 1e-12) << u.z;  // crest and toe left out
  }
}

TEST(Repose, TooFewBinsGiveNoAngle) {
  const SlopeFit f = fit_slope({{0, 1}, {1, 0.5}}, 0);
  EXPECT_TRUE(std::isnan(f.angle_deg));
  EXPECT_TRUE(std::isnan(fit_slope({}, 0).angle_deg));
}

TEST(Repose, ProfileTakesTheHighestSphereTopPerBin) {
  const std::vector<Eigen::Vector4d> s = {{0.5, 0, 1.0, 0.1}, {0.6, 0, 2.0, 0.2}, {1.5, 0, 0.5, 0.1}, {3.5, 0, 9, 0.1}};
  const auto p = surface_profile(s, 0, 3, 1, 0, 5);  // the last sphere is outside [0, 3)
  ASSERT_EQ(p.size(), 2u);
  EXPECT_DOUBLE_EQ(p[0].x, 0.6);  // the x of the highest sphere, not the bin centre
  EXPECT_DOUBLE_EQ(p[0].z, 2.2);
  EXPECT_DOUBLE_EQ(p[1].z, 0.6);
}

TEST(Repose, BuiltHeapInThePaperBoxGivesItsAngles) {
  // Spheres laid on the surfaces of a known heap: wedges of 40° on both plates (wall high, plate
  // edge low) and a triangle of 48° on the floor, in the paper's box at full size.
  PilingConfig c;
  const double r = 0.4e-3, d = 2 * r;
  std::vector<Eigen::Vector4d> s;
  const double z0 = c.divider(), a = c.plate(), L = c.L();
  for (double x = r; x < a; x += 0.5 * d) {
    const double left = z0 + std::min(c.fill(), std::tan(rad(40)) * (a - x)), right = z0 + std::min(c.fill(), std::tan(rad(40)) * (x));
    s.push_back({x, 0.01, left - r, r});
    s.push_back({L - x, 0.01, right - r, r});
  }
  for (double x = r; x < L; x += 0.5 * d) {
    const double h = std::max(d, std::tan(rad(48)) * (0.25 * L - std::abs(x - 0.5 * L)));
    s.push_back({x, 0.02, std::min(h, 0.8 * z0) - r, r});
  }
  ReposeResult res;
  measure_repose(c, s, 2 * d, res);  // bins of d
  EXPECT_NEAR(res.internal.left.angle_deg, 40, 1.0);
  EXPECT_NEAR(res.internal.right.angle_deg, 40, 1.0);
  EXPECT_NEAR(res.external.mean_deg(), 48, 1.0);
}
