#include "scenario/scenario_speed.hpp"

#include "clumpkit/dem/engine/contact_laws.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace clumpkit::dem {

SpeedScale scenario_speed(const World& w, const std::vector<InsertionGroup>& groups) {
  SpeedScale s;
  const auto consider = [&](double v, const auto& what) {
    if (v > s.speed) s = {v, what()};
  };
  for (std::size_t g = 0; g < groups.size(); ++g)  // first, so that a group's bodies are named by their group
    consider(groups[g].how.velocity.norm(), [&] { return fmt::format("the velocity of bodies[{}]", g); });
  for (std::size_t i = 0; i < w.bodies.size(); ++i)
    consider(w.bodies[i].v.norm(), [&] { return fmt::format("the starting velocity of body {}", i); });
  // The scene's extent along gravity: z = -x.g/|g|.
  const double g = w.gravity.norm();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  const auto extend = [&](const Eigen::Vector3d& x) {
    if (g == 0) return;
    const double z = -x.dot(w.gravity) / g;
    lo = std::min(lo, z), hi = std::max(hi, z);
  };
  for (const auto& b : w.bodies) extend(b.x);
  for (const auto& grp : groups)
    for (int c = 0; c < 8; ++c)
      extend({c & 1 ? grp.how.hi.x() : grp.how.lo.x(), c & 2 ? grp.how.hi.y() : grp.how.lo.y(), c & 4 ? grp.how.hi.z() : grp.how.lo.z()});
  for (const auto& p : w.planes) extend(p.point);
  for (std::size_t k = 0; k < w.meshes.size(); ++k) {
    const MeshWall& m = w.meshes[k];
    double reach = 0;  // the furthest vertex from the rotation axis
    const Eigen::Vector3d axis = m.motion.axis.normalized();
    for (const auto& v : m.rest) {
      extend(v);
      const Eigen::Vector3d d = v - m.motion.axis_point;
      reach = std::max(reach, (d - d.dot(axis) * axis).norm());
    }
    double wall = m.motion.velocity.norm() + std::abs(m.motion.angular_velocity) * reach;
    for (const auto& [t, v] : m.motion.velocity_profile) wall = std::max(wall, v.norm());
    for (std::size_t i = 1; i < m.motion.angle_profile.size(); ++i) {
      const auto& [t0, a0] = m.motion.angle_profile[i - 1];
      const auto& [t1, a1] = m.motion.angle_profile[i];
      wall = std::max(wall, std::abs(a1 - a0) / (t1 - t0) * reach);
    }
    consider(wall, [&] { return fmt::format("the motion of wall {}", k); });
  }
  if (g > 0 && hi > lo)
    consider(std::sqrt(2 * g * (hi - lo)), [&] { return fmt::format("a fall of {:.3g} m under gravity {:.3g} m/s^2", hi - lo, g); });
  return s;
}

std::string speed_cause(const World& w, const SpeedScale& v, double max_overlap) {
  if (!(v.speed > 0) || w.spheres.empty()) return "";
  double worst_overlap = 0, shortest_contact = std::numeric_limits<double>::infinity();
  for (const auto& s : w.spheres) {
    const Material& m = w.materials[s.material];
    const double mass = w.bodies[s.body].mass;
    const double E_wall = m.elastic.youngs_modulus / (1 - m.elastic.poisson_ratio * m.elastic.poisson_ratio);  // on a rigid wall
    worst_overlap = std::max(worst_overlap, hertz_max_overlap(mass, s.radius, E_wall, v.speed) / s.radius);
    shortest_contact = std::min(shortest_contact, hertz_contact_time(mass / 2, s.radius / 2, effective_youngs(m.elastic, m.elastic), v.speed));
  }
  const std::string at = fmt::format("bodies meet at up to about {:.3g} m/s ({})", v.speed, v.source);
  if (worst_overlap > max_overlap)
    return fmt::format("{}, and at that speed Hertz theory itself overlaps a sphere by {:.0f} % of its radius, beyond "
                       "simulation.max_overlap {:.0f} %: the materials are too soft for the speed (not a time-step "
                       "problem); slow the bodies, stiffen the materials or raise simulation.max_overlap",
                       at, 100 * worst_overlap, 100 * max_overlap);
  if (w.dt > 0.1 * shortest_contact)
    return fmt::format("{}, and at that speed a Hertz contact lasts {:.3g} s, {:.1f} steps of {:.3g} s (10 or more are "
                       "needed): set simulation.impact_speed = {:.3g} so that the time step is chosen for it, or slow the bodies",
                       at, shortest_contact, shortest_contact / w.dt, w.dt, v.speed);
  return "";
}

}  // namespace clumpkit::dem
