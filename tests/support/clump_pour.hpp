#pragma once
// A small pour for libdem's thread and ordering tests: three-sphere clumps inserted at random
// into an 8 mm box (five planes) up to `height` (30 mm), friction 0.5, cdt rolling friction 0.05, gravity,
// dt 2 us; not yet stepped. Header-only: tests that use it link clumpkit::dem.
#include "clumpkit/dem/engine/insertion.hpp"
#include "clumpkit/dem/engine/step.hpp"
#include "clumpkit/dem/engine/world.hpp"

#include <cstdint>

namespace clumpkit::test {

inline dem::World clump_pour(int count, std::uint64_t seed, int threads, double height = 30e-3) {
  using namespace dem;
  World w;
  w.materials = {{{5e6, 0.3}, 2500}};  // E 5 MPa, nu 0.3
  set_interaction(w, 0, 0, {0.4, 0.5, 0.05});
  w.rolling = RollingModel::cdt;
  w.gravity = {0, 0, -9.81};
  w.threads = threads;
  const double L = 8e-3, r = 0.4e-3;
  for (int k = 0; k < 3; ++k) {
    w.planes.push_back({Eigen::Vector3d::Zero(), Eigen::Vector3d::Unit(k), 0});
    if (k < 2) w.planes.push_back({Eigen::Vector3d::Constant(L), -Eigen::Vector3d::Unit(k), 0});
  }
  BodyTemplate t;
  t.spheres = {{{-0.5 * r, 0, 0}, r}, {{0.5 * r, 0, 0}, r}, {{0, 0.6 * r, 0}, 0.8 * r}};
  t.mass = 1e-6;
  t.inertia = {2e-14, 3e-14, 4e-14};
  Insertion how;
  how.lo = {0, 0, 0};
  how.hi = {L, L, height};
  how.count = count;
  how.seed = seed;
  insert_bodies(w, t, how);
  w.dt = 2e-6;
  return w;
}

// The same pour on one thread, never reordered, stepped `steps` times: a bed forming, with
// contacts and their histories (about 230 contacts after 12,500 steps from 10 mm).
inline dem::World stepped_pour(int count, std::uint64_t seed, double height, int steps) {
  dem::World w = clump_pour(count, seed, 1, height);
  w.sort_every = 0;
  for (int s = 0; s < steps; ++s) dem::step(w);
  return w;
}

}  // namespace clumpkit::test
