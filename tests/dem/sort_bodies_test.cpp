// sort_bodies: reordering the bodies by place changes nothing physical (forces, contact
// histories), keeps runs bit-identical on any thread count and across a checkpoint resume.
#include "clumpkit/dem/engine/checkpoint.hpp"
#include "clumpkit/dem/engine/neighbour_list.hpp"
#include "clumpkit/dem/engine/step.hpp"
#include "support/clump_pour.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <tuple>

using namespace clumpkit::dem;

namespace {

// 300 three-sphere clumps (900 spheres, support/clump_pour.hpp) inserted up to `height`; sorting
// on from the first sphere, every 400 steps.
World pour_world(int threads, double height = 30e-3) {
  World w = clumpkit::test::clump_pour(300, 5, threads, height);
  w.sort_every = 400;
  w.sort_min_spheres = 0;
  return w;
}

// The bodies' states as a multiset (order-free), to compare a world with its reordering.
std::vector<std::tuple<double, double, double, double, double, double>> states(const World& w) {
  std::vector<std::tuple<double, double, double, double, double, double>> s;
  for (const auto& b : w.bodies) s.emplace_back(b.x.x(), b.x.y(), b.x.z(), b.v.x(), b.v.y(), b.v.z());
  std::sort(s.begin(), s.end());
  return s;
}

}  // namespace

TEST(SortBodies, ReorderKeepsForcesAndContactHistories) {
  World w = pour_world(1, 10e-3);  // a low column: a bed of ~230 contacts after 12,500 steps (25 ms)
  w.sort_every = 0;  // unsorted until here: insertion order
  for (int s = 0; s < 12500; ++s) step(w);
  ASSERT_GT(contact_count(w), 150u);  // a bed
  World sorted = w;
  sort_bodies(sorted);
  bool moved = false;
  for (std::size_t b = 0; b < w.bodies.size(); ++b) moved = moved || sorted.bodies[b].x != w.bodies[b].x;
  ASSERT_TRUE(moved) << "the pour should leave the insertion order unsorted";
  EXPECT_EQ(states(sorted), states(w));  // a permutation, bit for bit
  // Each body's spheres follow it.
  for (const auto& s : sorted.spheres) EXPECT_LT(s.body, static_cast<int>(sorted.bodies.size()));
  // The same forces from the same contacts (the sums in another order: round-off only).
  compute_forces(w);
  compute_forces(sorted);
  EXPECT_EQ(contact_count(sorted), contact_count(w));
  double shear_w = 0, shear_s = 0;
  for (const auto& h : contact_histories(w)) shear_w += h.shear.norm() + h.roll.norm();
  for (const auto& h : contact_histories(sorted)) shear_s += h.shear.norm() + h.roll.norm();
  EXPECT_GT(shear_w, 0);
  EXPECT_NEAR(shear_s, shear_w, 1e-12 * shear_w);
  const auto key = [](const Body& b) { return std::make_tuple(b.x.x(), b.x.y(), b.x.z()); };
  std::vector<const Body*> a, c;
  for (const auto& b : w.bodies) a.push_back(&b);
  for (const auto& b : sorted.bodies) c.push_back(&b);
  std::sort(a.begin(), a.end(), [&](auto* x, auto* y) { return key(*x) < key(*y); });
  std::sort(c.begin(), c.end(), [&](auto* x, auto* y) { return key(*x) < key(*y); });
  double fmax = 0;
  for (const Body* b : a) fmax = std::max(fmax, b->force.norm());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_LT((a[k]->force - c[k]->force).norm(), 1e-10 * fmax) << k;
    EXPECT_LT((a[k]->torque - c[k]->torque).norm(), 1e-10 * fmax * 1e-3) << k;
  }
}

TEST(SortBodies, SortedRunIsBitIdenticalOnOneAndTwoThreadsAndAcrossAResume) {
  World one = pour_world(1), two = pour_world(2);
  for (int s = 0; s < 36000; ++s) step(one), step(two);
  // Resume from a checkpoint taken between two sorts; both runs go on to step 42000.
  const auto dir = clumpkit::test::scratch_dir();
  write_checkpoint(dir / "cp.bin", two, RunCursor{}, "pour");
  World resumed = pour_world(2);
  RunCursor cursor;
  read_checkpoint(dir / "cp.bin", resumed, cursor, "pour");
  for (int s = 36000; s < 42000; ++s) step(one), step(two), step(resumed);
  ASSERT_GT(contact_count(one), 150u);
  for (std::size_t k = 0; k < one.bodies.size(); ++k) {
    EXPECT_EQ(one.bodies[k].x, two.bodies[k].x) << k;
    EXPECT_EQ(one.bodies[k].L, two.bodies[k].L) << k;
    EXPECT_EQ(two.bodies[k].x, resumed.bodies[k].x) << k;
    EXPECT_EQ(two.bodies[k].v, resumed.bodies[k].v) << k;
  }
}
