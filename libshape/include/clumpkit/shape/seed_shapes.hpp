#pragma once
// Parametric, watertight, smooth seed meshes.
//
// Along the length axis x = u L/2, u in [-1, 1], the cross-section is a superellipse
// |y/w|^n + |z/t|^n = 1 with half-width w(u) ∝ (1+u)^b_w (1-u)^a and half-thickness
// t(u) ∝ (1+u)^b_t (1-u)^a, each scaled so its maximum is W/2 and T/2. a = b = 1/2, n = 2
// is an ellipsoid; b > 1/2 makes the u = -1 end pointed, a < 1/2 makes the u = +1 end blunt.
#include "clumpkit/shape/mesh.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace clumpkit::shape {

enum class SeedKind { sesame, ellipsoid, soybean, maize, rice, wheat };

struct SeedShape {
  double length = 0, width = 0, thickness = 0;  // m
  double blunt_exponent = 0.5;                  // a: the u = +1 end
  double width_tip_exponent = 0.5;              // b_w: the u = -1 end, in width
  double thickness_tip_exponent = 0.5;          // b_t: the u = -1 end, in thickness
  double section_exponent = 2.0;                // n: 2 elliptic, larger is boxier
  // When set, b_t is solved so the mesh volume is this fraction of the ellipsoid pi/6 L W T.
  std::optional<double> ellipsoid_volume_fraction;
};

struct SeedResolution {
  int rings = 120;     // stations along the length
  int segments = 72;   // points around each cross-section
};

SeedKind parse_seed_kind(const std::string& name);  // throws clumpkit::Error listing the kinds
std::string to_string(SeedKind kind);
std::vector<std::string> seed_kind_names();

// The kind's defaults (sesame: Table 1 means of the reference paper, volume 2.6491 mm^3).
SeedShape seed_defaults(SeedKind kind);
// Throws clumpkit::Error when dimensions are not positive and finite or not L >= W >= T.
Mesh make_seed(const SeedShape& shape, const SeedResolution& resolution = {});

// A closed surface from pole to pole: point(0, 0) and point(rings, 0) are the two poles, point(k,
// j) for 0 < k < rings the j-th of `segments` points around ring k. Outward oriented. Seeds,
// surfaces of revolution and star-shaped rocks are of this kind.
Mesh pole_to_pole_mesh(int rings, int segments, const std::function<Eigen::Vector3d(int ring, int segment)>& point);

}  // namespace clumpkit::shape
