// The Verlet neighbour list (libdem/src/engine/neighbours.cpp, neighbour_list.hpp): it finds every
// touching pair a brute-force search finds, across rebuilds; a rebuild carries the contact
// histories so that a run does not notice it; removing bodies keeps the others' histories.
#include "clumpkit/dem/engine/neighbour_list.hpp"
#include "clumpkit/dem/engine/step.hpp"
#include "support/clump_pour.hpp"

#include <gtest/gtest.h>

#include <random>

using namespace clumpkit::dem;

namespace {

// Sphere-sphere pairs of different bodies that overlap, and spheres overlapping a plane, by
// brute force over the world's current sphere centres.
std::size_t touching_by_brute_force(const World& w) {
  std::vector<Eigen::Vector3d> c;
  for (const auto& s : w.spheres) c.push_back(w.bodies[s.body].x + w.bodies[s.body].q * s.offset);
  std::size_t n = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    for (std::size_t j = i + 1; j < c.size(); ++j)
      if (w.spheres[i].body != w.spheres[j].body && (c[i] - c[j]).norm() < w.spheres[i].radius + w.spheres[j].radius) ++n;
    for (const auto& p : w.planes)
      if ((c[i] - p.point).dot(p.normal) < w.spheres[i].radius) ++n;
  }
  return n;
}

// A pour stepped into a loose bed: contacts forming and breaking, several rebuilds.
World bed(int steps) { return clumpkit::test::stepped_pour(300, 5, 10e-3, steps); }

}  // namespace

TEST(NeighbourList, FindsEveryTouchingPairThatABruteForceSearchFinds) {
  World w = clumpkit::test::clump_pour(300, 5, 1, 10e-3);
  w.sort_every = 0;
  long checked = 0;
  for (int s = 1; s <= 12000; ++s) {
    step(w);
    if (s % 1500 == 0) {
      EXPECT_EQ(contact_count(w), touching_by_brute_force(w)) << "step " << s;
      ++checked;
    }
  }
  EXPECT_GT(contact_count(w), 100u);  // a bed, not a gas
  EXPECT_GT(neighbour_list_stats(w).builds, 3);    // and the list was rebuilt on the way
  EXPECT_EQ(checked, 8);
}

TEST(NeighbourList, ARebuildCarriesTheHistoriesSoTheRunDoesNotNoticeIt) {
  World a = bed(8000);
  World b = a;
  ASSERT_GT(contact_count(a), 50u);
  double carried = 0;
  for (const auto& h : contact_histories(a)) carried += h.shear.norm();
  ASSERT_GT(carried, 0);  // histories worth carrying
  restore_contact_histories(b, contact_histories(b));  // b rebuilds its list at the next evaluation
  const long builds = neighbour_list_stats(b).builds;
  for (int s = 0; s < 500; ++s) step(a), step(b);
  EXPECT_GT(neighbour_list_stats(b).builds, builds);
  for (std::size_t k = 0; k < a.bodies.size(); ++k) {
    EXPECT_EQ(a.bodies[k].x, b.bodies[k].x) << k;
    EXPECT_EQ(a.bodies[k].L, b.bodies[k].L) << k;
  }
}

TEST(NeighbourList, RemovingBodiesKeepsTheOthersHistories) {
  World w = bed(8000);
  // Each evaluation moves the shear springs on by v_t dt: compare one more evaluation of the
  // whole world with one of the world without the removed bodies.
  World whole = w;
  compute_forces(whole);
  const std::vector<HistoryRecord> before = contact_histories(whole);
  // Drop the last 30 bodies: the others keep their sphere indices, so their records must come back unchanged.
  std::vector<char> drop(w.bodies.size(), 0);
  for (std::size_t b = w.bodies.size() - 30; b < w.bodies.size(); ++b) drop[b] = 1;
  std::uint64_t first_dropped = w.spheres.size();
  for (std::size_t i = 0; i < w.spheres.size(); ++i)
    if (drop[w.spheres[i].body]) first_dropped = std::min<std::uint64_t>(first_dropped, i);
  const std::size_t bodies = w.bodies.size();
  remove_bodies(w, drop);
  ASSERT_EQ(w.bodies.size(), bodies - 30);
  ASSERT_EQ(w.spheres.size(), 3 * (bodies - 30));
  compute_forces(w);
  const std::vector<HistoryRecord> after = contact_histories(w);
  std::size_t kept = 0;
  for (const auto& h : before) {
    const bool wall = h.a & HistoryRecord::wall_bit;
    const std::uint64_t i = h.a & ~HistoryRecord::wall_bit;
    if (i >= first_dropped || (!wall && h.b >= first_dropped)) continue;
    ++kept;
    bool found = false;
    for (const auto& g : after)
      if (g.a == h.a && g.b == h.b) found = g.shear == h.shear && g.roll == h.roll;
    EXPECT_TRUE(found) << "pair " << h.a << "-" << h.b;
  }
  EXPECT_GT(kept, 20u);
}

// The list's skin decides only how often it is rebuilt: a skin of a fiftieth of a radius rebuilds
// it every few steps while clumps land on the floor and the set of spheres near a wall changes
// (so each rebuild moves the wall contacts of the spheres already touching to new slots); the run
// is the same bit for bit.
TEST(NeighbourList, AnySkinGivesTheSameRunBitForBit) {
  World a = clumpkit::test::clump_pour(300, 5, 1, 10e-3), b = a;
  b.neighbour_skin = 0.02 * 0.4e-3;
  for (int s = 0; s < 15000; ++s) step(a), step(b);
  EXPECT_GT(neighbour_list_stats(b).builds, 20 * neighbour_list_stats(a).builds);
  EXPECT_GT(contact_count(a), 100u);
  EXPECT_EQ(contact_count(a), contact_count(b));
  for (std::size_t k = 0; k < a.bodies.size(); ++k) {
    EXPECT_EQ(a.bodies[k].x, b.bodies[k].x) << k;
    EXPECT_EQ(a.bodies[k].L, b.bodies[k].L) << k;
  }
}

// Wall-contact slots belong only to the spheres near a wall: a block of 8,000 spheres on a floor,
// one layer of them near it, takes less memory a sphere than eight slots a sphere would.
TEST(NeighbourList, OnlyTheSpheresNearAWallHoldWallContactSlots) {
  World w;
  w.materials = {{{5e6, 0.3}, 2500}};
  set_interaction(w, 0, 0, {0.4, 0.5, 0.05});
  w.planes.push_back({Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 0});
  const double r = 0.5e-3;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j)
      for (int k = 0; k < 20; ++k) add_sphere(w, r, 2500, 0, {2.2 * r * i, 2.2 * r * j, 0.9 * r + 2.2 * r * k});
  w.dt = 1e-7;
  step(w);
  constexpr double eight_slots = 8 * (16 + 4 * 24);  // bytes: eight wall contacts (key, wall, springs, force, torque)
  EXPECT_LT(static_cast<double>(memory_bytes(w)) / static_cast<double>(w.spheres.size()), eight_slots);
  EXPECT_EQ(contact_count(w), 400u);  // the bottom layer, pressed 0.1 r into the floor
}

TEST(NeighbourList, MemoryGrowsWithTheSpheres) {
  const World small = bed(10), large = clumpkit::test::stepped_pour(600, 5, 20e-3, 10);
  EXPECT_GT(memory_bytes(small), 900 * sizeof(Sphere));
  EXPECT_GT(memory_bytes(large), memory_bytes(small));
}

TEST(NeighbourList, NamesTheContactsOverlappingBeyondARatio) {
  World w;
  w.materials = {{{1e7, 0.3}, 1000}};
  set_interaction(w, 0, 0, {});
  w.planes = {Plane{}};  // z = 0, normal up
  const double r = 1e-3;
  add_sphere(w, r, 1000, 0, {0, 0, 0.7 * r});       // overlap 0.3 r
  add_sphere(w, r, 1000, 0, {5 * r, 0, 0.9 * r});   // overlap 0.1 r
  add_sphere(w, r, 1000, 0, {10 * r, 0, 1.5 * r});  // clear of the plane
  add_sphere(w, 0.5 * r, 1000, 0, {10 * r, 0, 2.75 * r});  // into the sphere below by 0.25 r: 0.5 of its own radius
  compute_forces(w);
  const std::vector<DeepOverlap> deep = overlaps_beyond(w, 0.2);
  ASSERT_EQ(deep.size(), 2u);
  EXPECT_EQ(deep[0].sphere, 2);  // the pair first
  EXPECT_EQ(deep[0].partner, 3);
  EXPECT_EQ(deep[0].wall, -1);
  EXPECT_NEAR(deep[0].ratio, 0.5, 1e-9);  // over the smaller radius
  EXPECT_EQ(deep[1].sphere, 0);
  EXPECT_EQ(deep[1].partner, -1);
  EXPECT_EQ(deep[1].wall, 0);
  EXPECT_NEAR(deep[1].ratio, 0.3, 1e-6);  // stored as a float
  EXPECT_EQ(overlaps_beyond(w, 0.05).size(), 3u);
  EXPECT_EQ(overlaps_beyond(w, 0.35).size(), 1u);
  EXPECT_TRUE(overlaps_beyond(w, 0.6).empty());
}

TEST(NeighbourList, ACopiedWorldHasContactsOfItsOwn) {
  World a = bed(200);
  World b = a;  // a deep copy of the neighbour list and its histories
  for (int s = 0; s < 200; ++s) step(b);
  EXPECT_EQ(contact_histories(a), contact_histories(bed(200)));  // a is where it was
  World c = std::move(b);
  EXPECT_GT(neighbour_list_stats(c).builds, 0);
  b = a;  // a moved-from world can be assigned again
  EXPECT_EQ(contact_histories(b), contact_histories(a));
}
