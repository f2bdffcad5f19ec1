// Size classes: the medians of equal-probability bins of N(1, sd) (closed form: the normal
// quantiles), the same classes in the piling config and in `export --sizes`, and the native
// insertion drawing each body's size from them, each class about equally often.
#include "clumpkit/dem/engine/insertion.hpp"
#include "clumpkit/dem/piling/piling.hpp"
#include "clumpkit/shape/size_family.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

#include <map>

using namespace clumpkit;
using namespace clumpkit::dem;

TEST(SizeClasses, NormalClassesAreTheBinMedians) {
  const auto k = shape::normal_size_classes(1, 0.048, 5);
  ASSERT_EQ(k.size(), 5u);
  // z(0.1), z(0.3), z(0.5): -1.2815516, -0.5244005, 0 (the quintile mid-points).
  EXPECT_NEAR(k[0].scale, 1 - 0.048 * 1.2815516, 1e-7);
  EXPECT_NEAR(k[1].scale, 1 - 0.048 * 0.5244005, 1e-7);
  EXPECT_DOUBLE_EQ(k[2].scale, 1);
  EXPECT_NEAR(k[3].scale + k[1].scale, 2, 1e-12);
  for (const auto& c : k) EXPECT_DOUBLE_EQ(c.fraction, 0.2);
  PilingConfig c;
  const auto scales = size_class_scales(c);  // the piling test's classes: the same numbers
  for (std::size_t i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(scales[i], k[i].scale);
  c.size_sd = 0;
  EXPECT_EQ(size_class_scales(c), std::vector<double>{1.0});
  test::expect_error([] { shape::normal_size_classes(1, 0.1, 100000000); }, "1 to 1000 BINS");
  test::expect_error([] { shape::parse_size_family("normal:1,1,5"); }, "non-positive sizes");
  test::expect_error([] { shape::parse_size_family("0.9,nan"); }, "not a finite number");
}

TEST(SizeClasses, InsertionDrawsEveryClassAboutEquallyOften) {
  World w;
  w.materials = {{{1e7, 0.3}, 1000}};
  set_interaction(w, 0, 0, {});
  BodyTemplate t;
  t.spheres = {{{0, 0, 0}, 0.5e-3}};
  t.mass = 1e-6;
  t.inertia = {1e-13, 1e-13, 1e-13};
  Insertion how;
  how.lo = {0, 0, 0};
  how.hi = {0.05, 0.05, 0.05};
  how.count = 600;
  how.size_classes = {0.9, 1.0, 1.1};
  const InsertionResult r = insert_bodies(w, t, how);
  ASSERT_EQ(r.inserted, 600);
  std::map<double, int> seen;
  for (double s : r.scales) ++seen[s];
  ASSERT_EQ(seen.size(), 3u);  // only the classes
  for (const auto& [s, n] : seen) EXPECT_NEAR(n, 200, 45) << s;  // binomial sd 11.5: ~4 sd
  for (std::size_t k = 0; k < r.scales.size(); ++k)
    EXPECT_NEAR(w.spheres[k].radius, 0.5e-3 * r.scales[k], 1e-15);
}
