// The read-out on synthetic heaps in the paper's box with the roughness real piles have:
// seed-sized bumps, one seed standing up on a slope, a cliff at a plate edge, a toe layer of
// scattered seeds. Each heap is built on known slopes; the read-out must recover them within
// 1 degree, or refuse the side and say why.
#include "clumpkit/dem/piling/piling_readout.hpp"
#include "clumpkit/dem/engine/output.hpp"
#include "clumpkit/dem/engine/world.hpp"
#include "support/test_meshes.hpp"

#include <fmt/format.h>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>

using namespace clumpkit::dem;

namespace {

double rad(double deg) { return deg * std::numbers::pi / 180; }

constexpr double d = 1.6e-3, r = 0.5 * d;  // seed-sized spheres, d_eq of the sesame clumps

struct Heap {
  double internal = 40, external = 47;
  double bump = 0.5 * d;  // each surface seed's top lies up to this above the surface
  std::uint64_t seed = 7;
};

// Spheres along the heap's surfaces (two per d along x, at random depth across the width) plus
// a body of random spheres below them; the top of each surface sphere is the surface height plus
// a uniform bump in [0, bump).
std::vector<Eigen::Vector4d> build_heap(const PilingConfig& c, const Heap& h) {
  std::mt19937_64 rng(h.seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Eigen::Vector4d> s;
  const double z0 = c.divider(), a = c.plate(), L = c.L(), W = c.W();
  const auto put = [&](double x, double surface, double floor) {
    const double top = surface + h.bump * u(rng);
    s.push_back({x, W * u(rng), top - r, r});
    for (double z = top - 3 * d; z > floor + r; z -= 2 * d) s.push_back({x, W * u(rng), z - d * u(rng), r});  // below
  };
  // Seeds every half diameter on average, at random places along x.
  for (double x = r * u(rng); x < a; x += 0.5 * d * (0.5 + u(rng))) {
    put(x, z0 + std::min(c.fill(), std::tan(rad(h.internal)) * (a - x)), z0);  // left plate: high at the wall
    const double xr = L - a + r + (a - 2 * r) * u(rng);                          // right plate, high at its wall
    put(xr, z0 + std::min(c.fill(), std::tan(rad(h.internal)) * (xr - (L - a))), z0);
  }
  for (double x = r * u(rng); x < L; x += 0.5 * d * (0.5 + u(rng))) {
    const double rise = std::tan(rad(h.external)) * (0.25 * L - std::abs(x - 0.5 * L));
    if (rise > 0) put(x, rise, 0);
  }
  return s;
}

ReposeResult read(const PilingConfig& c, const std::vector<Eigen::Vector4d>& s) {
  ReposeResult res;
  measure_repose(c, s, d, res);
  return res;
}

std::string sides(const ReposeResult& res) {
  std::string t = "internal " + std::to_string(res.internal.left.angle_deg) + " / " + std::to_string(res.internal.right.angle_deg) +
                  ", external " + std::to_string(res.external.left.angle_deg) + " / " + std::to_string(res.external.right.angle_deg);
  for (const auto& n : res.notes) t += "\n  note: " + n;
  return t;
}

void expect_angles(const ReposeResult& res, const Heap& h) {
  for (const SlopeFit* f : {&res.internal.left, &res.internal.right})
    EXPECT_NEAR(f->angle_deg, h.internal, 1.0) << sides(res);
  for (const SlopeFit* f : {&res.external.left, &res.external.right})
    EXPECT_NEAR(f->angle_deg, h.external, 1.0) << sides(res);
}

}  // namespace

TEST(ReposeHeaps, RoughHeapComesBackWithinOneDegreeAndStandardErrorsCoverIt) {
  const PilingConfig c;
  for (std::uint64_t seed : {1, 2, 3}) {
    Heap h;
    h.seed = seed;
    const ReposeResult res = read(c, build_heap(c, h));
    expect_angles(res, h);
    for (const SlopeFit* f : {&res.internal.left, &res.internal.right, &res.external.left, &res.external.right}) {
      EXPECT_GE(f->points, 10);
      EXPECT_GT(f->angle_se_deg, 0);
      EXPECT_LT(f->angle_se_deg, 1.0);
      EXPECT_LT(f->x_from, f->x_to);
    }
    EXPECT_GT(res.internal.se_deg(), 0);
    EXPECT_LT(res.internal.se_deg(), std::max(res.internal.left.angle_se_deg, res.internal.right.angle_se_deg));
  }
}

TEST(ReposeHeaps, OneSeedStandingUpOnTheSlopeDoesNotEndTheFit) {
  // A seed standing on end half-way up each slope: a column two seed lengths high. The walk
  // from the toe that stopped at the first bin above the band ended the fit there.
  const PilingConfig c;
  Heap h;
  auto s = build_heap(c, h);
  const double z0 = c.divider(), a = c.plate();
  const double run = 0.5 * c.fill() / std::tan(rad(h.internal));  // half-way up each slope
  for (double x : {a - run, c.L() - a + run})
    for (int k = 0; k < 3; ++k) s.push_back({x, 0.01, z0 + 0.5 * c.fill() + r + k * d, r});
  for (double x : {0.1 * a, c.L() - 0.1 * a})  // and one on each crest plateau
    for (int k = 0; k < 3; ++k) s.push_back({x, 0.01, z0 + c.fill() + r + k * d, r});
  const ReposeResult res = read(c, s);
  expect_angles(res, h);
  EXPECT_GE(res.internal.left.points, 10) << sides(res);
}

TEST(ReposeHeaps, ToeLayerOfScatteredSeedsIsLeftOut) {
  // Seeds that bounced off the pile lie one layer deep on the floor up to both end walls.
  const PilingConfig c;
  Heap h;
  auto s = build_heap(c, h);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < 120; ++k) {
    const double x = u(rng) < 0.5 ? 0.25 * c.L() * u(rng) : c.L() - 0.25 * c.L() * u(rng);
    s.push_back({x, c.W() * u(rng), r, r});
  }
  const ReposeResult res = read(c, s);
  expect_angles(res, h);
}

TEST(ReposeHeaps, CliffAtThePlateEdgeIsRefusedWithTheReason) {
  // The left plate did not drain: the fill stands flat to the plate edge.
  const PilingConfig c;
  Heap h;
  auto s = build_heap(c, h);
  std::erase_if(s, [&](const Eigen::Vector4d& q) { return q[0] < c.plate() && q[2] > c.divider(); });
  for (double x = r; x < c.plate(); x += 0.5 * d) s.push_back({x, 0.01, c.divider() + c.fill() - r, r});
  const ReposeResult res = read(c, s);
  EXPECT_TRUE(std::isnan(res.internal.left.angle_deg)) << sides(res);
  EXPECT_NEAR(res.internal.right.angle_deg, h.internal, 1.0) << sides(res);
  EXPECT_NEAR(res.internal.mean_deg(), h.internal, 1.0);  // the mean of the side that has one
  bool said = false;
  for (const auto& n : res.notes) said = said || n.find("left plate did not drain") != std::string::npos;
  EXPECT_TRUE(said) << sides(res);
}

TEST(ReposeHeaps, SensitivityBlockCoversBinsAndBands) {
  const PilingConfig c;
  Heap h;
  const auto v = repose_sensitivity(c, build_heap(c, h), d);
  ASSERT_EQ(v.size(), 9u);
  for (const auto& x : v) {
    EXPECT_NEAR(x.internal_deg, h.internal, 1.0) << x.bin_diameters << " " << x.trim;
    EXPECT_NEAR(x.external_deg, h.external, 1.0) << x.bin_diameters << " " << x.trim;
  }
}

TEST(ReposeHeaps, MovingSeedsAreLeftOutOfTheReadOut) {
  // A seed rolling down the slope, well above the surface, is left out whole.
  std::vector<SeedSphere> state{{{0, 0, 0, 1}, 1, 0.0}, {{1, 0, 0, 1}, 1, 0.01}, {{5, 0, 9, 1}, 2, 0.2}, {{6, 0, 9, 1}, 2, 0.01}};
  const RestingSpheres rest = resting_spheres(state, 0.05);
  EXPECT_EQ(rest.seeds, 2);
  EXPECT_EQ(rest.moving, 1);
  ASSERT_EQ(rest.spheres.size(), 2u);
  EXPECT_EQ(rest.spheres[1][0], 1);
}

TEST(ReposeHeaps, FrameAndDumpOfOneStateReadAlike) {
  // The same heap as a clumpkit VTP frame and as a LIGGGHTS dump: the same read-out.
  const PilingConfig c;
  Heap h;
  const auto s = build_heap(c, h);
  World w;
  w.materials = {{{1e7, 0.3}, 1000}};
  for (const auto& q : s) add_body(w, {{Eigen::Vector3d::Zero(), q[3]}}, 1e-6, Eigen::Vector3d::Constant(1e-12), 0, q.head<3>());
  const auto dir = clumpkit::test::scratch_dir();
  clumpkit::test::write_text(dir / "frame.vtp", spheres_vtp(w));
  std::string dump = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n" + std::to_string(s.size()) +
                     "\nITEM: BOX BOUNDS ff ff ff\n0 0.2\n0 0.034\n0 0.2\nITEM: ATOMS id mol type x y z radius vx vy vz\n";
  for (std::size_t i = 0; i < s.size(); ++i)
    dump += fmt::format("{} {} 1 {:.17g} {:.17g} {:.17g} {:.17g} 0 0 0\n", i + 1, i + 1, s[i][0], s[i][1], s[i][2], s[i][3]);
  clumpkit::test::write_text(dir / "final.dump", dump);
  ReposeResult a, b;
  read_out(c, read_final_state(dir / "frame.vtp"), d, a);
  read_out(c, read_final_state(dir / "final.dump"), d, b);
  EXPECT_NEAR(a.internal.mean_deg(), b.internal.mean_deg(), 1e-6);
  EXPECT_NEAR(a.external.mean_deg(), b.external.mean_deg(), 1e-6);
  expect_angles(a, h);
  clumpkit::test::write_text(dir / "bad.dump", "ITEM: ATOMS id x y z\n1 0 0 0\n");
  clumpkit::test::expect_error([&] { read_final_state(dir / "bad.dump"); }, "no 'radius' column");
  clumpkit::test::write_text(dir / "junk.txt", "hello\n");
  clumpkit::test::expect_error([&] { read_final_state(dir / "junk.txt"); }, "neither a VTP frame nor a LIGGGHTS/LAMMPS dump");
}

TEST(ReposeHeaps, ResultJsonReadsBackForAStudyToReuse) {
  const PilingConfig c;
  Heap h;
  ReposeResult r;
  std::vector<SeedSphere> state;
  for (const auto& q : build_heap(c, h)) state.push_back({q, static_cast<long>(state.size()), 0.0});
  read_out(c, state, d, r);
  r.particles = 7, r.bulk_density = 600, r.fingerprint = "abc-native", r.drain_end = "converged";
  r.drain_readouts = {{0.5, 40, NAN, 0.01}};
  const auto dir = clumpkit::test::scratch_dir();
  clumpkit::test::write_text(dir / "result.json", repose_json(r, c));
  const ReposeResult back = repose_from_json(dir / "result.json");
  EXPECT_DOUBLE_EQ(back.internal.mean_deg(), r.internal.mean_deg());
  EXPECT_DOUBLE_EQ(back.external.se_deg(), r.external.se_deg());
  EXPECT_EQ(back.internal.left.points, r.internal.left.points);
  EXPECT_EQ(back.sensitivity.size(), 9u);
  EXPECT_EQ(back.fingerprint, "abc-native");
  EXPECT_EQ(back.particles, 7);
  EXPECT_TRUE(std::isnan(back.drain_readouts[0].external_deg));
  clumpkit::test::write_text(dir / "bad.json", "{\"internal\": 1}");
  clumpkit::test::expect_error([&] { repose_from_json(dir / "bad.json"); }, "delete it to run the pile again");
  // The fingerprint changes with any config value or the clump, not with the thread count.
  clumpkit::shape::Clump clump;
  clump.spheres = {{{0, 0, 0}, 1e-3}};
  PilingConfig other = c;
  other.threads = 2;
  EXPECT_EQ(piling_fingerprint(c, clump), piling_fingerprint(other, clump));
  other.seed_seed.friction += 1e-12;
  EXPECT_NE(piling_fingerprint(c, clump), piling_fingerprint(other, clump));
  const std::string before = piling_fingerprint(c, clump);
  clump.spheres[0].radius = std::nextafter(clump.spheres[0].radius, 1.0);
  EXPECT_NE(piling_fingerprint(c, clump), before);
}

// A state is measured only in a box it can be a drained pile of: the built heap passes in its
// own box; in a larger or smaller one, above the strike-off level, or with the plates bare it is
// refused, each time with the reason.
TEST(ReposeHeaps, AStateIsRefusedInABoxItCannotBeAPileOf) {
  const PilingConfig c = study_piling_config();
  const Heap h;
  std::vector<SeedSphere> state;
  for (const auto& q : build_heap(c, h)) state.push_back({q, static_cast<long>(state.size()), 0.0});
  check_state_is_a_pile_of(c, state, "the heap");
  PilingConfig larger = c;
  larger.scale = 1.0;
  clumpkit::test::expect_error([&] { check_state_is_a_pile_of(larger, state, "the heap"); }, "a smaller box's pile");
  PilingConfig smaller = c;
  smaller.scale = 0.2;
  clumpkit::test::expect_error([&] { check_state_is_a_pile_of(smaller, state, "the heap"); }, "seeds lie outside");
  auto high = state;
  high.push_back({{0.5 * c.L(), 0.5 * c.W(), c.divider() + 3 * c.fill(), r}, static_cast<long>(high.size()), 0.0});
  clumpkit::test::expect_error([&] { check_state_is_a_pile_of(c, high, "the heap"); }, "above the strike-off level");
  std::vector<SeedSphere> pour;
  for (const auto& s : state)
    if (s.xyzr.z() < c.divider()) pour.push_back(s);
  clumpkit::test::expect_error([&] { check_state_is_a_pile_of(c, pour, "the pour"); }, "no seed rests on either plate");
  clumpkit::test::expect_error([&] { check_state_is_a_pile_of(c, {}, "nothing"); }, "no seeds");
}
