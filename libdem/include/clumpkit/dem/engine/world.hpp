#pragma once
// The DEM state: rigid bodies (single spheres or clumps), their spheres, plane walls,
// materials and pair interactions. Plain data; stepping is free functions (step.hpp).
#include "clumpkit/dem/engine/contact_laws.hpp"
#include "clumpkit/dem/engine/contacts.hpp"
#include "clumpkit/dem/engine/mesh_wall.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

namespace clumpkit::dem {

struct Material {
  ElasticProperties elastic;
  double density = 0;  // kg/m^3 (informative: bodies carry their own mass)
};

// What two materials do when they touch.
struct Interaction {
  double restitution = 0.5;
  double friction = 0.5;
  double rolling_friction = 0;
  double rolling_damping = 0.3;  // eta_r of the EPSD model
};

struct Body {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();      // centre of mass, m
  Eigen::Vector3d v = Eigen::Vector3d::Zero();      // m/s
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // body -> space
  Eigen::Vector3d L = Eigen::Vector3d::Zero();      // angular momentum, space frame
  double mass = 0;                                   // kg
  Eigen::Vector3d inertia = Eigen::Vector3d::Ones(); // principal moments, body frame, kg m^2
  bool fixed = false;
  std::uint64_t id = 0;  // stable through sorting and removals: the order of creation in its world
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();

  Eigen::Vector3d omega() const {  // w = Q I^-1 Q^T L
    return q * (q.conjugate() * L).cwiseQuotient(inertia);
  }
};

struct Sphere {
  int body = 0;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // body frame, from the centre of mass
  double radius = 0;
  int material = 0;
};

struct Plane {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // into the side where particles live
  int material = 0;
};

struct World {
  std::vector<Body> bodies;
  std::vector<Sphere> spheres;
  std::vector<Plane> planes;
  std::vector<MeshWall> meshes;
  std::vector<Material> materials;
  std::vector<Interaction> interactions;  // materials.size()^2, row-major by material pair
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();
  double dt = 1e-6;
  double time = 0;
  std::uint64_t next_body_id = 0;  // the id add_body gives next
  RollingModel rolling = RollingModel::none;
  ContactStore contacts;  // neighbour list, contact histories, work arrays (libdem/src/contact_state.hpp)
  int threads = 0;        // OpenMP threads for the force loop and the integrator; 0: OpenMP's default
  // The Verlet list's margin beyond contact (m), read at its first build; 0: half the largest
  // radius. A speed setting: any skin gives the same run bit for bit (bench/RESULTS.md).
  double neighbour_skin = 0;
  // Steps between reorderings of the bodies by place (sort_bodies), at the steps whose index
  // round(time / dt) is a multiple, in worlds of sort_min_spheres spheres or more; 0: never.
  // Body indices then change during a run (what a body is, is its data).
  int sort_every = 1000;
  std::size_t sort_min_spheres = 4096;
  bool forces_ready = false;
  // Diagnostics of the last force evaluation.
  double max_overlap_ratio = 0;             // largest overlap / sphere radius (wall_reactions in step.hpp: the walls' loads)

  const Interaction& interaction(int a, int b) const {
    return interactions[static_cast<std::size_t>(a) * materials.size() + static_cast<std::size_t>(b)];
  }
};

// Adds a rigid body made of spheres given in its principal body frame (COM at the origin).
int add_body(World& w, const std::vector<std::pair<Eigen::Vector3d, double>>& spheres, double mass,
             const Eigen::Vector3d& inertia, int material, const Eigen::Vector3d& position,
             const Eigen::Quaterniond& orientation = Eigen::Quaterniond::Identity());
// A single solid sphere: m = rho 4/3 pi r^3, I = 2/5 m r^2.
int add_sphere(World& w, double radius, double density, int material, const Eigen::Vector3d& position);
// Sets one interaction for the pair (a, b) and (b, a).
void set_interaction(World& w, int a, int b, const Interaction& i);

}  // namespace clumpkit::dem
