#pragma once
// The contact bookkeeping of a World: a Verlet neighbour list with a skin over linked cells
// (rebuilt only when some sphere or wall has moved far enough to close the skin), the tangential
// and rolling-spring history carried on its entries across rebuilds, a few wall-contact slots
// per sphere, and the force loop's work arrays. World holds it through ContactStore
// (contacts.hpp); neighbours.cpp, forces.cpp and wall_contacts.cpp fill it.
#include "clumpkit/dem/engine/contact_laws.hpp"
#include "clumpkit/dem/engine/contacts.hpp"

#include <Eigen/Dense>

#include <cstdint>
#include <vector>

namespace clumpkit::dem {

// One touching (sphere, wall feature) contact.
// (No member initialisers: slots are scratch space, written whole when a contact is made.)
struct WallContact {
  std::uint64_t key;      // plane k: k; mesh k, feature: a hash of (k, feature kind, feature id) with bit 62 set
  int wall;               // plane index, or planes.size() + mesh index
  float overlap;          // delta / the sphere's radius, last evaluation (in what would be padding)
  Eigen::Vector3d shear, roll;
  Eigen::Vector3d force, torque;  // on the sphere (torque about its body's COM), last evaluation
};
static_assert(sizeof(WallContact) == 16 + 4 * sizeof(Eigen::Vector3d), "the overlap fills the padding after wall");

// A body as its contacts read it, in one record (the pair loop reads it for every touching pair,
// so one cache line or two instead of a whole Body and a spin array beside it).
struct BodyMotion {
  Eigen::Vector3d x, v, omega;  // centre of mass, velocity, spin (space frame), this evaluation
  double mass;                  // kg
  double contact_mass;          // the mass a contact's reduced mass takes: infinite for a fixed body
};

// The force and torque summed on a sphere (the pair loop scatters both into one record).
struct SphereLoad {
  Eigen::Vector3d force, torque;
};

// What a pair entry did at the last evaluation: the force on i, the torques about the centres of
// mass of i and j.
struct PairResult {
  Eigen::Vector3d force, torque_i, torque_j;
};

// The entries that reach past their thread's run of rows in the pair loop (forces.cpp): found
// once a list build for its thread count, ascending, with each one's row; every thread evaluates
// a share of them first, keeping what each did (read where the entry touches).
struct CrossEntries {
  long builds = -1;  // the build (ContactState::builds) and the thread count they were found for
  int threads = 0;
  std::vector<int> entry, row;
  std::vector<PairResult> result;
};

// The body and material of a sphere, packed for the same reason.
struct SphereOwner {
  int body, material;
};

struct ContactState {
  static constexpr int wall_slots = 8;  // wall contacts a sphere may have at once

  double skin = 0;                       // m; 0: chosen from the radii at the first build
  long builds = 0;                       // neighbour-list builds so far (diagnostic)
  std::size_t built_for = 0;             // sphere count of the current list
  std::vector<Eigen::Vector3d> reference;        // sphere centres at the last build
  std::vector<std::vector<Eigen::Vector3d>> mesh_reference;  // mesh vertices at the last build

  // Pair entries of sphere i: [first[i], first[i+1]), partners j > i ascending.
  std::vector<int> first, other;
  std::vector<Eigen::Vector3d> shear, roll;      // history per entry
  std::vector<std::uint8_t> touching;            // entry in contact at the last evaluation
  // Entries in which sphere j is the partner, ascending i: [rev_first[j], rev_first[j+1]) of rev_entry.
  std::vector<int> rev_first, rev_entry, rev_row;  // rev_row: the i of each such entry

  // Planes within reach of sphere i at the last build, bit k for plane k (all bits beyond 64 planes).
  std::vector<std::uint64_t> plane_mask;
  // Mesh-wall candidates of sphere i: [mesh_first[i], mesh_first[i+1]) of mesh_id / mesh_triangle,
  // grouped by mesh (so one mesh's triangles form one span).
  std::vector<int> mesh_first, mesh_id, mesh_triangle;

  // Spheres with a plane or mesh candidate at the last build, ascending: the only ones that can
  // touch a wall before the next build (the others' wall_count is 0).
  std::vector<int> wall_spheres;
  // wall_slots per sphere of wall_spheres (the k-th such sphere's at k * wall_slots; wall_block[i]
  // is that k, or -1); wall_count[i] of them in use.
  std::vector<WallContact> wall;
  std::vector<int> wall_block, wall_count;
  WallContact* wall_slots_of(std::size_t i) { return wall.data() + static_cast<std::size_t>(wall_block[i]) * wall_slots; }
  const WallContact* wall_slots_of(std::size_t i) const { return wall.data() + static_cast<std::size_t>(wall_block[i]) * wall_slots; }

  // Per sphere and per body, the force and torque of the last evaluation (work arrays).
  std::vector<Eigen::Vector4d> sphere_xr;        // centre (space frame) and radius, this evaluation
  std::vector<SphereLoad> sphere_load;
  CrossEntries cross;                            // the pair loop's entries across its threads' runs
  std::vector<SphereOwner> sphere_owner;         // body and material per sphere, this evaluation
  std::vector<Eigen::Matrix3d> body_rotation;
  std::vector<BodyMotion> body_motion;
  std::vector<int> body_first;                   // spheres of body b: [body_first[b], body_first[b+1])
  std::vector<PairParameters> parameters;        // per material pair, row-major

  Eigen::Vector3d centre(std::size_t i) const { return sphere_xr[i].head<3>(); }

  // Histories to pick up at the next build (from a checkpoint, or bodies reordered or removed),
  // sorted by (a, b): sphere pairs by i then j, wall records (a with wall_bit) after them.
  std::vector<HistoryRecord> pending;
};

}  // namespace clumpkit::dem
