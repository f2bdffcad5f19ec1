#pragma once
// One contact, from its geometry to what it does to its two bodies: the pair constants of two
// materials, the Hertz-Mindlin laws (contact_laws.hpp) and the dispatch to the world's rolling
// model. Inline: forces.cpp calls it for every touching pair, wall_contacts.cpp for every wall
// contact, inside their loops.
#include "clumpkit/dem/engine/contact_laws.hpp"
#include "clumpkit/dem/engine/world.hpp"
#include "engine/contact_state.hpp"

#include <Eigen/Dense>

namespace clumpkit::dem {

// What one contact does: the force on i, the torques about the centres of mass of i and j.
struct ContactResponse {
  Eigen::Vector3d f, torque_i, torque_j;
};

// The two bodies of a contact as the laws see them (j absent for a wall).
struct BodySide {
  const BodyMotion* body = nullptr;
};

// E*, G*, beta and the friction coefficients of materials ma and mb.
inline PairParameters pair_parameters(const World& w, int ma, int mb) {
  const Interaction& it = w.interaction(ma, mb);
  return {effective_youngs(w.materials[ma].elastic, w.materials[mb].elastic),
          effective_shear(w.materials[ma].elastic, w.materials[mb].elastic), damping_ratio(it.restitution),
          it.friction, it.rolling_friction, it.rolling_damping};
}

// v + w x (c - x): the velocity of body b's material point at c.
inline Eigen::Vector3d point_velocity(const BodyMotion& b, const Eigen::Vector3d& c) { return b.v + b.omega.cross(c - b.x); }

// Hertz-Mindlin with the world's rolling model; updates the contact's shear and rolling spring.
inline ContactResponse respond(const World& w, const ContactGeometry& g, const PairParameters& p,
                               Eigen::Vector3d& shear, Eigen::Vector3d& spring, const BodySide& i,
                               const BodySide& j) {
  const NormalForce fn = hertz_normal(p, g);
  const Eigen::Vector3d vt = g.v_rel - fn.vn * g.n;
  const Eigen::Vector3d ft = tangential_history(shear, vt, g.n, w.dt, fn, p.friction);
  ContactResponse r;
  r.f = fn.total * g.n + ft;
  r.torque_i = (g.point - i.body->x).cross(r.f);
  r.torque_j = j.body ? Eigen::Vector3d(-(g.point - j.body->x).cross(r.f)) : Eigen::Vector3d::Zero();
  if (p.rolling_friction <= 0 || w.rolling == RollingModel::none) return r;
  if (w.rolling == RollingModel::standard) {
    r.torque_i += rolling_standard(p.rolling_friction, fn.total, (g.point - i.body->x).norm(), i.body->omega);
    if (j.body) r.torque_j += rolling_standard(p.rolling_friction, fn.total, (g.point - j.body->x).norm(), j.body->omega);
    return r;
  }
  Eigen::Vector3d tau;
  const Eigen::Vector3d omega_rel = j.body ? Eigen::Vector3d(i.body->omega - j.body->omega) : i.body->omega;
  if (w.rolling == RollingModel::cdt) {
    tau = rolling_cdt(p.rolling_friction, fn, g, omega_rel);
  } else {
    const double inertia_r = epsd_rolling_inertia(i.body->mass * g.r_i * g.r_i,
                                                  j.body ? j.body->mass * g.r_j * g.r_j : INFINITY);
    tau = rolling_epsd(spring, p, fn, g, inertia_r, omega_rel, w.dt);
  }
  r.torque_i += tau;
  r.torque_j -= tau;
  return r;
}

}  // namespace clumpkit::dem
