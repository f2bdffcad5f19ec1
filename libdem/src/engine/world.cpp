#include "clumpkit/dem/engine/world.hpp"

#include "clumpkit/error.hpp"

#include <numbers>

namespace clumpkit::dem {

int add_body(World& w, const std::vector<std::pair<Eigen::Vector3d, double>>& spheres, double mass,
             const Eigen::Vector3d& inertia, int material, const Eigen::Vector3d& position,
             const Eigen::Quaterniond& orientation) {
  if (!(mass > 0) || !(inertia.minCoeff() > 0)) throw Error("a body needs a positive mass and inertia");
  if (material < 0 || material >= static_cast<int>(w.materials.size())) throw Error("unknown material index");
  Body b;
  b.x = position;
  b.q = orientation.normalized();
  b.mass = mass;
  b.inertia = inertia;
  b.id = w.next_body_id++;
  b.force = mass * w.gravity;  // no contact yet: valid forces when added during a run
  w.bodies.push_back(b);
  const int id = static_cast<int>(w.bodies.size()) - 1;
  for (const auto& [offset, r] : spheres) w.spheres.push_back({id, offset, r, material});
  return id;
}

int add_sphere(World& w, double radius, double density, int material, const Eigen::Vector3d& position) {
  const double m = density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  return add_body(w, {{Eigen::Vector3d::Zero(), radius}}, m, Eigen::Vector3d::Constant(0.4 * m * radius * radius),
                  material, position);
}

void set_interaction(World& w, int a, int b, const Interaction& i) {
  const std::size_t n = w.materials.size();
  if (w.interactions.size() != n * n) w.interactions.assign(n * n, Interaction{});
  w.interactions[a * n + b] = i;
  w.interactions[b * n + a] = i;
}

}  // namespace clumpkit::dem
