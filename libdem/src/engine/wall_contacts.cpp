#include "engine/wall_contacts.hpp"

#include "clumpkit/error.hpp"
#include "engine/contact_response.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <span>

namespace clumpkit::dem {
namespace {

// splitmix64 finaliser: spreads wall-feature keys.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t mesh_feature_key(std::size_t k, const MeshContact& mc) {
  const std::uint64_t h = mix((k << 2) | static_cast<std::uint64_t>(mc.feature)) * 3 ^
                          mix(mc.feature_id + 0x9e3779b97f4a7c15ULL * (k + 1));
  return (h >> 2) | (std::uint64_t(1) << 62);  // planes use their small index
}

}  // namespace

void wall_contacts(World& w, const std::vector<PairParameters>& table, std::size_t i, double& max_overlap) {
  ContactState& cs = *w.contacts;
  const std::uint64_t planes_near = cs.plane_mask[i];
  const Sphere& si = w.spheres[i];
  const BodyMotion& b = cs.body_motion[si.body];
  const Eigen::Vector3d p = cs.centre(i);
  const BodySide side{&b};
  WallContact* slots = cs.wall_slots_of(i);  // i is near a wall: it has its slots
  const int old_count = cs.wall_count[i];
  WallContact now[ContactState::wall_slots];  // uninitialised scratch
  int count = 0;
  const std::size_t nm = w.materials.size();
  const auto add = [&](std::uint64_t key, int wall, const ContactGeometry& g, int material, const Eigen::Vector3d& drift) {
    if (count == ContactState::wall_slots)
      throw Error(fmt::format("sphere {} touches more than {} wall features at t = {:.6g} s; coarsen the wall mesh "
                              "or check for a crushed particle", i, ContactState::wall_slots, w.time));
    WallContact c;
    c.key = key, c.wall = wall, c.overlap = static_cast<float>(g.delta / si.radius), c.shear.setZero(), c.roll.setZero();
    for (int s = 0; s < old_count; ++s)
      if (slots[s].key == key) c.shear = slots[s].shear, c.roll = slots[s].roll;
    ContactGeometry gg = g;
    gg.v_rel -= drift;
    const ContactResponse r = respond(w, gg, table[si.material * nm + material], c.shear, c.roll, side, BodySide{});
    c.force = r.f, c.torque = r.torque_i;  // summed into the body by compute_forces
    max_overlap = std::max(max_overlap, g.delta / si.radius);
    now[count++] = c;
  };
  for (std::size_t k = 0; k < w.planes.size(); ++k) {
    if (!(planes_near >> std::min<std::size_t>(k, 63) & 1)) continue;
    const Plane& pl = w.planes[k];
    const double h = (p - pl.point).dot(pl.normal), delta = si.radius - h;
    if (delta <= 0) continue;
    ContactGeometry g;
    g.delta = delta;
    g.n = pl.normal;
    g.point = p - g.n * (si.radius - 0.5 * delta);
    g.r_eff = g.r_i = si.radius;
    g.m_eff = b.mass;
    g.v_rel = point_velocity(b, g.point);
    add(k, static_cast<int>(k), g, pl.material, Eigen::Vector3d::Zero());
  }
  // Mesh walls: candidates come grouped by mesh, each mesh's triangles one span.
  for (int c = cs.mesh_first[i]; c < cs.mesh_first[i + 1];) {
    const int k = cs.mesh_id[c];
    int e = c;
    while (e < cs.mesh_first[i + 1] && cs.mesh_id[e] == k) ++e;
    const MeshWall& mw = w.meshes[k];
    for (const MeshContact& mc : mesh_contacts(mw, p, si.radius, std::span<const int>(&cs.mesh_triangle[c], e - c))) {
      const double dist = mc.distance;
      if (dist <= 0) continue;
      ContactGeometry g;
      g.delta = si.radius - dist;
      g.n = (p - mc.point) / dist;
      g.point = mc.point - 0.5 * g.delta * g.n;  // midway between the wall and the sphere surface
      g.r_eff = g.r_i = si.radius;
      g.m_eff = b.mass;
      g.v_rel = point_velocity(b, g.point);
      add(mesh_feature_key(k, mc), static_cast<int>(w.planes.size()) + k, g, mw.material,
          wall_velocity(mw, mc.point, w.time));
    }
    c = e;
  }
  std::copy(now, now + count, slots);
  cs.wall_count[i] = count;
}

}  // namespace clumpkit::dem
