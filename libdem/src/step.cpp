#include "clumpkit/dem/step.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_set>

namespace clumpkit::dem {
namespace {

struct SphereState {
  Eigen::Vector3d p;  // centre, space frame
};

// Contact geometry, computed once and handed to the laws.
struct ContactGeometry {
  double delta = 0;          // overlap
  Eigen::Vector3d n;         // unit normal, from j (or the wall) to i
  Eigen::Vector3d point;     // contact point
  double r_eff = 0, m_eff = 0;
  double r_i = 0, r_j = 0;   // sphere radii (r_j = 0 for a wall)
  Eigen::Vector3d v_rel;     // velocity of i's material point relative to j's, at the contact
};

Eigen::Vector3d point_velocity(const Body& b, const Eigen::Vector3d& c) { return b.v + b.omega().cross(c - b.x); }

// splitmix64 finaliser: spreads contact-history keys.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

PairParameters parameters(const World& w, int ma, int mb) {
  const Interaction& it = w.interaction(ma, mb);
  return {effective_youngs(w.materials[ma].elastic, w.materials[mb].elastic),
          effective_shear(w.materials[ma].elastic, w.materials[mb].elastic), damping_ratio(it.restitution),
          it.friction, it.rolling_friction};
}

// Applies the contact force (and rolling torque) to body i and, when j >= 0, the reaction to j.
void apply_contact(World& w, const ContactGeometry& g, const PairParameters& p, std::uint64_t key, int bi, int bj,
                   std::unordered_set<std::uint64_t>& alive) {
  const double vn = g.v_rel.dot(g.n);
  const Eigen::Vector3d vt = g.v_rel - vn * g.n;
  const NormalForce fn = hertz_normal(p, g.r_eff, g.m_eff, g.delta, vn);
  Eigen::Vector3d& shear = w.shear.try_emplace(key, Eigen::Vector3d::Zero()).first->second;  // new contact: no history
  alive.insert(key);
  const Eigen::Vector3d ft = tangential_history(shear, vt, g.n, w.dt, fn, p.friction);
  const Eigen::Vector3d f = fn.total * g.n + ft;
  Body& a = w.bodies[bi];
  a.force += f;
  a.torque += (g.point - a.x).cross(f);
  Eigen::Vector3d tau_roll = Eigen::Vector3d::Zero();
  if (p.rolling_friction > 0) {
    if (w.rolling == RollingModel::standard) {
      a.torque += rolling_standard(p.rolling_friction, fn.total, (g.point - a.x).norm(), a.omega());
    } else if (w.rolling == RollingModel::cdt) {
      const Eigen::Vector3d wj = bj >= 0 ? w.bodies[bj].omega() : Eigen::Vector3d::Zero();
      tau_roll = rolling_cdt(p.rolling_friction, fn.elastic, g.r_eff, a.omega() - wj, g.n);
      a.torque += tau_roll;
    } else if (w.rolling == RollingModel::epsd) {
      const Eigen::Vector3d wj = bj >= 0 ? w.bodies[bj].omega() : Eigen::Vector3d::Zero();
      // I_r = 1.4 (m_i R_i^2)(m_j R_j^2)/(m_i R_i^2 + m_j R_j^2); a wall: 1.4 m_i R_i^2.
      const double ri = g.r_i, rj = g.r_j;
      const double ai = a.mass * ri * ri;
      const double inertia_r = bj >= 0 ? 1.4 * ai * (w.bodies[bj].mass * rj * rj) / (ai + w.bodies[bj].mass * rj * rj)
                                       : 1.4 * ai;
      Eigen::Vector3d& spring = w.rolling_spring.try_emplace(key, Eigen::Vector3d::Zero()).first->second;
      tau_roll = rolling_epsd(spring, p.rolling_friction, p.rolling_damping, fn.kn, fn.total, g.r_eff, inertia_r,
                              a.omega() - wj, g.n, w.dt);
      a.torque += tau_roll;
    }
  }
  if (bj >= 0) {
    Body& b = w.bodies[bj];
    b.force -= f;
    b.torque -= (g.point - b.x).cross(f);
    if (w.rolling == RollingModel::standard && p.rolling_friction > 0)
      b.torque += rolling_standard(p.rolling_friction, fn.total, (g.point - b.x).norm(), b.omega());
    if (w.rolling == RollingModel::cdt || w.rolling == RollingModel::epsd) b.torque -= tau_roll;
  }
}

// Free rotation about body axis k for time h: L_body turns by -theta, Q by +theta (theta = h L_k / I_k).
void rotate_about(Body& b, Eigen::Vector3d& Lb, int k, double h) {
  const double theta = h * Lb[k] / b.inertia[k];
  const Eigen::AngleAxisd r(theta, Eigen::Vector3d::Unit(k));
  Lb = r.inverse() * Lb;
  b.q = (b.q * Eigen::Quaterniond(r)).normalized();
}

}  // namespace

void compute_forces(World& w) {
  for (auto& b : w.bodies) {
    b.force = b.mass * w.gravity;
    b.torque.setZero();
  }
  const std::size_t n = w.spheres.size();
  std::vector<SphereState> s(n);
  double r_max = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Body& b = w.bodies[w.spheres[i].body];
    s[i].p = b.x + b.q * w.spheres[i].offset;
    r_max = std::max(r_max, w.spheres[i].radius);
  }
  std::unordered_set<std::uint64_t> alive;
  w.max_overlap_ratio = 0;
  w.plane_forces.assign(w.planes.size(), Eigen::Vector3d::Zero());

  // Sphere-sphere: linked cells of size 2 r_max, pairs of spheres of different bodies.
  if (n > 1) {
    const double cell = 2 * r_max;
    std::unordered_map<std::uint64_t, std::vector<int>> cells;
    const auto key_of = [&](const Eigen::Vector3d& p, int dx, int dy, int dz) {
      const auto c = [&](double x, int d) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(x / cell)) + d + (1 << 20)) & 0x1fffff; };
      return (c(p.x(), dx) << 42) | (c(p.y(), dy) << 21) | c(p.z(), dz);
    };
    for (std::size_t i = 0; i < n; ++i) cells[key_of(s[i].p, 0, 0, 0)].push_back(static_cast<int>(i));
    for (std::size_t i = 0; i < n; ++i)
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            auto it = cells.find(key_of(s[i].p, dx, dy, dz));
            if (it == cells.end()) continue;
            for (int j : it->second) {
              if (j <= static_cast<int>(i)) continue;
              const Sphere& si = w.spheres[i];
              const Sphere& sj = w.spheres[j];
              if (si.body == sj.body) continue;
              const Eigen::Vector3d d = s[i].p - s[j].p;
              const double dist = d.norm(), delta = si.radius + sj.radius - dist;
              if (delta <= 0 || dist == 0) continue;
              w.max_overlap_ratio = std::max(w.max_overlap_ratio, delta / std::min(si.radius, sj.radius));
              ContactGeometry g;
              g.delta = delta;
              g.n = d / dist;
              g.point = s[j].p + g.n * (sj.radius - 0.5 * delta);
              g.r_eff = harmonic(si.radius, sj.radius);
              g.r_i = si.radius, g.r_j = sj.radius;
              const Body& bi = w.bodies[si.body];
              const Body& bj = w.bodies[sj.body];
              g.m_eff = harmonic(bi.fixed ? INFINITY : bi.mass, bj.fixed ? INFINITY : bj.mass);
              g.v_rel = point_velocity(bi, g.point) - point_velocity(bj, g.point);
              apply_contact(w, g, parameters(w, si.material, sj.material), i * n + j, si.body, sj.body, alive);
            }
          }
  }
  // Sphere-plane.
  for (std::size_t k = 0; k < w.planes.size(); ++k) {
    const Plane& pl = w.planes[k];
    for (std::size_t i = 0; i < n; ++i) {
      const Sphere& si = w.spheres[i];
      const double h = (s[i].p - pl.point).dot(pl.normal), delta = si.radius - h;
      if (delta <= 0) continue;
      w.max_overlap_ratio = std::max(w.max_overlap_ratio, delta / si.radius);
      const Body& b = w.bodies[si.body];
      ContactGeometry g;
      g.delta = delta;
      g.n = pl.normal;
      g.point = s[i].p - g.n * (si.radius - 0.5 * delta);
      g.r_eff = si.radius;
      g.r_i = si.radius;
      g.m_eff = b.mass;
      g.v_rel = point_velocity(b, g.point);
      const Eigen::Vector3d before = w.bodies[si.body].force;
      apply_contact(w, g, parameters(w, si.material, pl.material), (n * n) + k * n + i, si.body, -1, alive);
      w.plane_forces[k] -= w.bodies[si.body].force - before;
    }
  }
  // Sphere-mesh walls: one contact per touched face, edge or vertex.
  w.mesh_forces.assign(w.meshes.size(), Eigen::Vector3d::Zero());
  for (std::size_t k = 0; k < w.meshes.size(); ++k) {
    const MeshWall& mw = w.meshes[k];
    for (std::size_t i = 0; i < n; ++i) {
      const Sphere& si = w.spheres[i];
      for (const MeshContact& mc : mesh_contacts(mw, s[i].p, si.radius)) {
        const double dist = mc.distance, delta = si.radius - dist;
        if (dist <= 0) continue;
        w.max_overlap_ratio = std::max(w.max_overlap_ratio, delta / si.radius);
        const Body& b = w.bodies[si.body];
        ContactGeometry g;
        g.delta = delta;
        g.n = (s[i].p - mc.point) / dist;
        g.point = mc.point - 0.5 * delta * g.n;  // midway between the wall and the sphere surface
        g.r_eff = si.radius;
        g.r_i = si.radius;
        g.m_eff = b.mass;
        g.v_rel = point_velocity(b, g.point) - wall_velocity(mw, mc.point, w.time);
        // History key: top bit set (disjoint from sphere pairs), then sphere, wall, feature.
        const std::uint64_t key = (std::uint64_t(1) << 63) ^ mix(i) ^ mix((k << 2) | static_cast<std::uint64_t>(mc.feature)) * 3 ^
                                  mix(mc.feature_id + 0x9e3779b97f4a7c15ULL * (k + 1));
        const Eigen::Vector3d before = w.bodies[si.body].force;
        apply_contact(w, g, parameters(w, si.material, mw.material), key, si.body, -1, alive);
        w.mesh_forces[k] -= w.bodies[si.body].force - before;
      }
    }
  }
  // Contact history lasts as long as the contact.
  for (auto* history : {&w.shear, &w.rolling_spring})
    for (auto it = history->begin(); it != history->end();)
      it = alive.count(it->first) ? std::next(it) : history->erase(it);
  w.forces_ready = true;
}

void step(World& w) {
  if (!w.forces_ready) compute_forces(w);
  const double h = w.dt;
  for (auto& b : w.bodies) {
    if (b.fixed) continue;
    b.v += 0.5 * h * b.force / b.mass;  // half kick
    b.L += 0.5 * h * b.torque;
    b.x += h * b.v;                     // drift
    Eigen::Vector3d Lb = b.q.conjugate() * b.L;  // free rotation X(h/2) Y(h/2) Z(h) Y(h/2) X(h/2)
    rotate_about(b, Lb, 0, 0.5 * h);
    rotate_about(b, Lb, 1, 0.5 * h);
    rotate_about(b, Lb, 2, h);
    rotate_about(b, Lb, 1, 0.5 * h);
    rotate_about(b, Lb, 0, 0.5 * h);
    b.L = b.q * Lb;
  }
  w.time += h;  // forces below belong to the end of the step (walls moved there)
  for (auto& m : w.meshes) move_wall(m, w.time);
  compute_forces(w);
  for (auto& b : w.bodies) {
    if (b.fixed) continue;
    b.v += 0.5 * h * b.force / b.mass;  // second half kick
    b.L += 0.5 * h * b.torque;
  }
}

double kinetic_energy(const World& w) {
  double e = 0;
  for (const auto& b : w.bodies) {
    if (b.fixed) continue;
    const Eigen::Vector3d Lb = b.q.conjugate() * b.L;
    e += 0.5 * b.mass * b.v.squaredNorm() + 0.5 * Lb.cwiseProduct(Lb).cwiseQuotient(b.inertia).sum();
  }
  return e;
}

Eigen::Vector3d total_angular_momentum(const World& w) {
  Eigen::Vector3d L = Eigen::Vector3d::Zero();
  for (const auto& b : w.bodies) L += b.L + b.mass * b.x.cross(b.v);
  return L;
}

}  // namespace clumpkit::dem
