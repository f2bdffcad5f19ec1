// The seed meter's walls (seed_meter.hpp): x across the plate, y from the front wall outwards
// (the hinge at y = -pivot_to_wall, the tongue's end at y = plate_length - pivot_to_wall), z up
// from the plate's upper face at its top position.
#include "clumpkit/dem/meter/seed_meter.hpp"

#include <algorithm>
#include <cmath>

namespace clumpkit::dem {
namespace {

constexpr int steel = 1;
constexpr double g = PilingProtocol::gravity;

// A box [lo, hi] as 12 outward triangles.
MeshWall box_wall(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const WallMotion& motion) {
  std::vector<Eigen::Vector3d> v;
  for (int k = 0; k < 8; ++k) v.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
  const std::vector<std::array<int, 3>> t = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return make_mesh_wall(v, t, steel, motion);
}

}  // namespace

MeterGeometry meter_geometry(const MeterConfig& c, double seed_reach, double insert_top) {
  MeterGeometry m;
  const double W = c.plate_width, d = c.pivot_to_wall, a = c.angle(), th = c.plate_thickness;
  WallMotion hinge;
  hinge.axis_point = {0, -d, 0};
  hinge.axis = Eigen::Vector3d::UnitX();  // a negative angle lowers the tongue
  m.plate = box_wall({0, -d, -th}, {W, c.tongue(), 0}, hinge);
  // The front wall (y = 0): from below the plate's lowest crossing of it up past the seeds, with
  // two holes from the bottom up to the clearance, drawn as rectangles around them.
  const double z_low = -d * std::tan(a) - th / std::cos(a) - 1e-3, z_top = std::max({insert_top + 2 * seed_reach, c.clearance + 2 * seed_reach, c.hopper_height});
  std::vector<Eigen::Vector3d> v;
  std::vector<std::array<int, 3>> t;
  const auto rect = [&](double x0, double x1, double z0, double z1) {
    if (!(x1 - x0 > 1e-9) || !(z1 - z0 > 1e-9)) return;
    const int b = static_cast<int>(v.size());
    v.insert(v.end(), {{x0, 0, z0}, {x1, 0, z0}, {x1, 0, z1}, {x0, 0, z1}});
    t.push_back({b, b + 1, b + 2});
    t.push_back({b, b + 2, b + 3});
  };
  const double h1 = 0.5 * (W - c.hole_spacing), h2 = 0.5 * (W + c.hole_spacing), hw = 0.5 * c.hole_width;
  rect(0, W, c.clearance, z_top);
  rect(0, h1 - hw, z_low, c.clearance);
  rect(h1 + hw, h2 - hw, z_low, c.clearance);
  rect(h2 + hw, W, z_low, c.clearance);
  m.front = make_mesh_wall(v, t, steel);
  m.planes = {{{0, 0, 0}, {1, 0, 0}, steel}, {{W, 0, 0}, {-1, 0, 0}, steel}, {{0, -d, 0}, {0, 1, 0}, steel}};
  constexpr double gap = PilingProtocol::insert_gap;  // between the walls and the insertion region
  m.hopper_lo = {gap, -d + gap, gap};
  m.hopper_hi = {W - gap, -gap, insert_top};
  const double end_low = -c.plate_length * std::sin(a) - th * std::cos(a);  // the tongue's end at the bottom of the stroke
  m.sensor_z = end_low - c.sensor_drop;
  m.fall_time = std::sqrt(2 * -m.sensor_z / g);
  return m;
}

std::vector<std::pair<double, double>> plate_angle_profile(const MeterConfig& c, double t0) {
  std::vector<std::pair<double, double>> p;
  const auto add = [&](double t, double theta) {
    if (p.empty() || t > p.back().first + 1e-12) p.emplace_back(t, theta);
  };
  for (int k = 0; k < c.oscillations; ++k) {
    const double s = t0 + k * c.period;
    add(s, 0);
    add(s + c.opening_time, -c.angle());
    add(s + c.stroke(), 0);
  }
  return p;
}

}  // namespace clumpkit::dem
