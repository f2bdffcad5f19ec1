#include "clumpkit/shape/clump.hpp"

#include "clumpkit/bounds.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/principal_frame.hpp"
#include "disjoint_sets.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace clumpkit::shape {

int sphere_groups(const std::vector<Sphere>& spheres) {
  DisjointSets sets(spheres.size());
  for (std::size_t i = 0; i < spheres.size(); ++i)
    for (std::size_t j = i + 1; j < spheres.size(); ++j)
      // touching within rounding (1e-9 of the radii) joins: a breakable clump's spheres touch exactly
      if ((spheres[i].centre - spheres[j].centre).norm() <= (spheres[i].radius + spheres[j].radius) * (1 + 1e-9))
        sets.join(static_cast<int>(i), static_cast<int>(j));
  int groups = 0;
  for (std::size_t i = 0; i < spheres.size(); ++i) groups += sets.find(static_cast<int>(i)) == static_cast<int>(i);
  return groups;
}

double Clump::min_radius() const {
  double r = spheres.empty() ? 0 : spheres[0].radius;
  for (const auto& s : spheres) r = std::min(r, s.radius);
  return r;
}

double Clump::max_radius() const {
  double r = 0;
  for (const auto& s : spheres) r = std::max(r, s.radius);
  return r;
}

void check_clump_spheres(const std::vector<Sphere>& spheres) {
  if (spheres.empty()) throw Error("a clump needs at least one sphere");
  if (spheres.size() > max_clump_spheres)
    throw Error(fmt::format("a clump of {} spheres is more than the {} clumpkit handles (the union's mass properties "
                            "and every contact search grow with the count); fit or import fewer",
                            spheres.size(), max_clump_spheres));
  double r_max = 0;
  for (const auto& s : spheres) {
    if (!s.centre.allFinite() || !std::isfinite(s.radius) || !(s.radius > 0))
      throw Error("a clump sphere has a non-finite centre or a radius that is not positive");
    r_max = std::max(r_max, s.radius);
  }
  checked(r_max, sphere_radius_bound, "the largest sphere's radius");
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    if (spheres[i].radius < min_radius_ratio * r_max)
      throw Error(fmt::format("sphere {} has radius {:g} m, {:.1e} of the largest ({:g} m): below the 1/{:.0f} clumpkit "
                              "handles (it would set the time step and the surface resolution for nothing); remove it",
                              i, spheres[i].radius, spheres[i].radius / r_max, r_max, 1 / min_radius_ratio));
    if ((spheres[i].centre - spheres[0].centre).norm() > max_extent_ratio * r_max)
      throw Error(fmt::format("sphere {} lies {:g} m from sphere 0, more than {:.0f} x the largest radius: not one "
                              "particle (split it, or check the units)",
                              i, (spheres[i].centre - spheres[0].centre).norm(), max_extent_ratio));
  }
  // A sphere listed twice changes nothing in the union but doubles every contact force there.
  const double same = 1e-12 * r_max;
  for (std::size_t i = 0; i < spheres.size(); ++i)
    for (std::size_t j = i + 1; j < spheres.size(); ++j)
      if ((spheres[i].centre - spheres[j].centre).norm() <= same && std::abs(spheres[i].radius - spheres[j].radius) <= same)
        throw Error(fmt::format("spheres {} and {} are the same sphere: it adds nothing to the shape or the mass, but a DEM "
                                "engine would count each of its contacts twice; remove one",
                                i, j));
}

std::vector<std::string> sphere_layout_notes(const std::vector<Sphere>& spheres) {
  std::vector<std::string> notes;
  const int groups = sphere_groups(spheres);
  if (groups > 1)
    notes.push_back(fmt::format("the spheres form {} separate groups that do not touch: the clump moves as one rigid "
                                "body across the gaps",
                                groups));
  std::vector<std::size_t> hidden;  // spheres inside another: |c_i - c_j| + r_i <= r_j
  for (std::size_t i = 0; i < spheres.size(); ++i)
    for (std::size_t j = 0; j < spheres.size(); ++j)
      if (i != j && spheres[i].radius < spheres[j].radius &&
          (spheres[i].centre - spheres[j].centre).norm() + spheres[i].radius <= spheres[j].radius) {
        hidden.push_back(i);
        break;
      }
  if (!hidden.empty())
    notes.push_back(fmt::format("sphere{} {} lie{} wholly inside a larger sphere: no part of the shape or the mass, but a "
                                "DEM engine still computes {} contacts (remove {} to save that work)",
                                hidden.size() > 1 ? "s" : "", fmt::join(hidden, ", "), hidden.size() > 1 ? "" : "s",
                                hidden.size() > 1 ? "their" : "its", hidden.size() > 1 ? "them" : "it"));
  return notes;
}

Clump canonical_clump(const std::vector<Sphere>& mesh_spheres) {
  check_clump_spheres(mesh_spheres);
  const UnionProperties u = union_properties(mesh_spheres);
  const PrincipalFrame frame = principal_frame(u.inertia);
  Clump c;
  c.rotation = frame.axes.transpose();
  c.translation = -c.rotation * u.centroid;
  // Spheres already in their canonical frame (within the integration error) stay exactly where
  // they are, so that export followed by import gives back the same numbers.
  const double size = std::cbrt(u.volume);
  if (u.centroid.norm() <= 1e-6 * size && (frame.axes - Eigen::Matrix3d::Identity()).norm() <= 1e-6) {
    c.rotation.setIdentity();
    c.translation.setZero();
  }
  for (const auto& s : mesh_spheres) c.spheres.push_back({c.rotation * s.centre + c.translation, s.radius});
  c.union_unit = u;
  c.union_unit.centroid.setZero();
  c.union_unit.inertia = frame.moments.asDiagonal();
  c.principal_moments = frame.moments;
  c.sum_unit = sum_of_spheres_properties(c.spheres);
  return c;
}

std::vector<Sphere> mesh_frame_spheres(const Clump& clump) {
  std::vector<Sphere> out;
  for (const auto& s : clump.spheres) out.push_back({clump.rotation.transpose() * (s.centre - clump.translation), s.radius});
  return out;
}

}  // namespace clumpkit::shape
