#include "clumpkit/shape/seed_shapes.hpp"

#include "clumpkit/error.hpp"
#include "clumpkit/shape/mesh_properties.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace clumpkit::shape {
namespace {

constexpr double mm = 1e-3;

// Profile (1+u)^b (1-u)^a; its maximum is at u* = (b - a)/(a + b).
double profile(double u, double a, double b) { return std::pow(1.0 + u, b) * std::pow(1.0 - u, a); }
double profile_max(double a, double b) { return profile((b - a) / (a + b), a, b); }

// sign(c)|c|^(2/n): a superellipse coordinate.
double super(double c, double n) { return std::copysign(std::pow(std::abs(c), 2.0 / n), c); }

Mesh tessellate(const SeedShape& s, const SeedResolution& res) {
  const double a = s.blunt_exponent, bw = s.width_tip_exponent, bt = s.thickness_tip_exponent;
  const double fw = profile_max(a, bw), ft = profile_max(a, bt);
  return pole_to_pole_mesh(res.rings, res.segments, [&](int k, int j) -> Eigen::Vector3d {
    if (k == 0) return {-s.length / 2, 0.0, 0.0};          // pointed pole, u = -1
    if (k == res.rings) return {s.length / 2, 0.0, 0.0};   // blunt pole, u = +1
    const double u = -std::cos(std::numbers::pi * k / res.rings);  // rings crowd at the ends
    const double w = 0.5 * s.width * profile(u, a, bw) / fw;
    const double t = 0.5 * s.thickness * profile(u, a, bt) / ft;
    const double th = 2.0 * std::numbers::pi * j / res.segments;
    return {u * s.length / 2, w * super(std::cos(th), s.section_exponent), t * super(std::sin(th), s.section_exponent)};
  });
}

void check_shape(const SeedShape& s) {
  for (double d : {s.length, s.width, s.thickness})
    if (!(std::isfinite(d) && d > 0))
      throw Error(fmt::format("seed dimensions must be positive and finite (got L {:g}, W {:g}, T {:g} mm)",
                              s.length / mm, s.width / mm, s.thickness / mm));
  if (s.length < s.width || s.width < s.thickness)
    throw Error(fmt::format("seed dimensions must satisfy L >= W >= T (got L {:g}, W {:g}, T {:g} mm); "
                            "swap them", s.length / mm, s.width / mm, s.thickness / mm));
}

}  // namespace

Mesh pole_to_pole_mesh(int rings, int segments, const std::function<Eigen::Vector3d(int ring, int segment)>& point) {
  Mesh m;
  m.vertices.push_back(point(0, 0));
  for (int k = 1; k < rings; ++k)
    for (int j = 0; j < segments; ++j) m.vertices.push_back(point(k, j));
  const int tip = static_cast<int>(m.vertices.size());
  m.vertices.push_back(point(rings, 0));
  const int n = segments;
  auto ring = [n](int k, int j) { return 1 + (k - 1) * n + (j % n); };
  for (int j = 0; j < n; ++j) m.faces.push_back({0, ring(1, j + 1), ring(1, j)});
  for (int k = 1; k + 1 < rings; ++k)
    for (int j = 0; j < n; ++j) {
      m.faces.push_back({ring(k, j), ring(k, j + 1), ring(k + 1, j + 1)});
      m.faces.push_back({ring(k, j), ring(k + 1, j + 1), ring(k + 1, j)});
    }
  for (int j = 0; j < n; ++j) m.faces.push_back({tip, ring(rings - 1, j), ring(rings - 1, j + 1)});
  if (signed_volume(m) < 0) flip_orientation(m);
  return m;
}

SeedKind parse_seed_kind(const std::string& name) {
  for (SeedKind k : {SeedKind::sesame, SeedKind::ellipsoid, SeedKind::soybean, SeedKind::maize, SeedKind::rice,
                     SeedKind::wheat})
    if (to_string(k) == name) return k;
  throw Error(fmt::format("unknown seed kind '{}'; use one of sesame, ellipsoid, soybean, maize, rice, wheat", name));
}

std::string to_string(SeedKind kind) {
  switch (kind) {
    case SeedKind::sesame: return "sesame";
    case SeedKind::ellipsoid: return "ellipsoid";
    case SeedKind::soybean: return "soybean";
    case SeedKind::maize: return "maize";
    case SeedKind::rice: return "rice";
    case SeedKind::wheat: return "wheat";
  }
  return "?";
}

std::vector<std::string> seed_kind_names() { return {"sesame", "ellipsoid", "soybean", "maize", "rice", "wheat"}; }

SeedShape seed_defaults(SeedKind kind) {
  SeedShape s;
  switch (kind) {
    case SeedKind::sesame: {
      // Table 1 (Solnechniy sesame): L 3.254, W 1.867, T 0.925 mm, mean volume 2.6491 mm^3;
      // one end pointed and thinner, the other rounded, widest and thickest mid-length.
      s.length = 3.254 * mm, s.width = 1.867 * mm, s.thickness = 0.925 * mm;
      s.width_tip_exponent = 0.7;
      s.thickness_tip_exponent = 0.9;
      s.ellipsoid_volume_fraction = 2.6491 / (std::numbers::pi / 6 * 3.254 * 1.867 * 0.925);
      break;
    }
    case SeedKind::ellipsoid:
      s.length = 3.254 * mm, s.width = 1.867 * mm, s.thickness = 0.925 * mm;
      break;
    case SeedKind::soybean:  // nearly spherical, slightly flattened: ~7.3 x 6.6 x 5.6 mm
      s.length = 7.3 * mm, s.width = 6.6 * mm, s.thickness = 5.6 * mm;
      s.section_exponent = 2.2;
      break;
    case SeedKind::maize:  // dent kernel: blunt crown, tapered tip, flat boxy section
      s.length = 11.5 * mm, s.width = 8.0 * mm, s.thickness = 4.5 * mm;
      s.blunt_exponent = 0.3, s.width_tip_exponent = 0.8, s.thickness_tip_exponent = 0.8;
      s.section_exponent = 3.0;
      break;
    case SeedKind::rice:  // long grain paddy, both ends slightly pointed
      s.length = 7.0 * mm, s.width = 2.3 * mm, s.thickness = 1.8 * mm;
      s.blunt_exponent = 0.6, s.width_tip_exponent = 0.6, s.thickness_tip_exponent = 0.6;
      break;
    case SeedKind::wheat:  // plump kernel, germ end a little pointed
      s.length = 6.3 * mm, s.width = 3.4 * mm, s.thickness = 3.0 * mm;
      s.blunt_exponent = 0.55, s.width_tip_exponent = 0.65, s.thickness_tip_exponent = 0.65;
      break;
  }
  return s;
}

Mesh make_seed(const SeedShape& shape, const SeedResolution& resolution) {
  check_shape(shape);
  if (resolution.rings < 4 || resolution.segments < 8)
    throw Error("seed resolution too coarse: use at least 4 rings and 8 segments");
  if (!shape.ellipsoid_volume_fraction) return tessellate(shape, resolution);
  const double target = *shape.ellipsoid_volume_fraction * std::numbers::pi / 6 * shape.length * shape.width *
                        shape.thickness;
  // Volume falls monotonically as the thickness tip exponent grows: bisect on it.
  SeedShape s = shape;
  double lo = s.blunt_exponent, hi = 4.0;
  s.thickness_tip_exponent = lo;
  if (signed_volume(tessellate(s, resolution)) < target)
    throw Error(fmt::format("a seed volume of {:.4g} mm^3 is too large for L {:g} x W {:g} x T {:g} mm",
                            target / (mm * mm * mm), s.length / mm, s.width / mm, s.thickness / mm));
  for (int it = 0; it < 60; ++it) {
    s.thickness_tip_exponent = 0.5 * (lo + hi);
    (signed_volume(tessellate(s, resolution)) > target ? lo : hi) = s.thickness_tip_exponent;
  }
  s.thickness_tip_exponent = 0.5 * (lo + hi);
  return tessellate(s, resolution);
}

}  // namespace clumpkit::shape
