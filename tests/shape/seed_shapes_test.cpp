#include "clumpkit/error.hpp"
#include "clumpkit/shape/mesh_health.hpp"
#include "clumpkit/shape/mesh_io.hpp"
#include "clumpkit/shape/mesh_properties.hpp"
#include "clumpkit/shape/seed_shapes.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace clumpkit;
using namespace clumpkit::shape;

namespace {
constexpr double mm = 1e-3, mm3 = 1e-9;
// Table 1 of the sesame paper.
constexpr double L = 3.254, W = 1.867, T = 0.925, V = 2.6491;

void expect_sesame(const Mesh& m) {
  const MeshProperties p = mesh_properties(m);
  EXPECT_NEAR(p.dimensions.length / mm / L, 1, 0.01);
  EXPECT_NEAR(p.dimensions.width / mm / W, 1, 0.01);
  EXPECT_NEAR(p.dimensions.thickness / mm / T, 1, 0.01);
  EXPECT_NEAR(p.volume / mm3 / V, 1, 0.02);
  // The taper matters: an ellipsoid of the same dimensions holds 2.942 mm^3.
  EXPECT_LT(p.volume / mm3, 0.95 * std::numbers::pi / 6 * L * W * T);
}
}  // namespace

TEST(SeedShapes, SesameMatchesTable1) { expect_sesame(make_seed(seed_defaults(SeedKind::sesame))); }

TEST(SeedShapes, ShippedSesameMeshMatchesTable1) {
  expect_sesame(load_mesh(test::source_path("meshes/sesame.stl"), LengthUnit::mm));
}

TEST(SeedShapes, SesameIsPointedAtOneEndAndRoundedAtTheOther) {
  // The half-width is larger near the rounded end (x > 0) than near the pointed end (x < 0).
  const Mesh m = make_seed(seed_defaults(SeedKind::sesame));
  double near_pointed = 0, near_round = 0;
  for (const auto& v : m.vertices) {
    if (std::abs(v.x() + 0.4 * L * mm) < 0.02 * mm) near_pointed = std::max(near_pointed, v.y());
    if (std::abs(v.x() - 0.4 * L * mm) < 0.02 * mm) near_round = std::max(near_round, v.y());
  }
  EXPECT_GT(near_round, 1.15 * near_pointed);
}

TEST(SeedShapes, EveryKindIsAClosedSolidWithItsDimensions) {
  for (const auto& name : seed_kind_names()) {
    SCOPED_TRACE(name);
    const SeedShape s = seed_defaults(parse_seed_kind(name));
    const Mesh m = make_seed(s, {60, 40});
    EXPECT_TRUE(mesh_health(m).closed_solid());
    const MeshProperties p = mesh_properties(m);
    EXPECT_NEAR(p.dimensions.length / s.length, 1, 1e-3);
    EXPECT_NEAR(p.dimensions.width / s.width, 1, 5e-3);
    EXPECT_NEAR(p.dimensions.thickness / s.thickness, 1, 5e-3);
  }
}

TEST(SeedShapes, CustomDimensionsKeepTheSesameTaper) {
  SeedShape s = seed_defaults(SeedKind::sesame);
  s.length *= 2, s.width *= 2, s.thickness *= 2;
  EXPECT_NEAR(mesh_properties(make_seed(s)).volume / (8 * V * mm3), 1, 0.01);
}

TEST(SeedShapes, BadParameters) {
  EXPECT_THROW(parse_seed_kind("peanut"), Error);
  SeedShape s = seed_defaults(SeedKind::rice);
  s.width = -1;
  EXPECT_THROW(make_seed(s), Error);
  s = seed_defaults(SeedKind::rice);
  std::swap(s.length, s.thickness);
  EXPECT_THROW(make_seed(s), Error);
}
