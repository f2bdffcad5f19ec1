// The oscillating seed meter: its config (round trip, bad values named), its walls (the holes
// open to the clearance at rest and by pivot_to_wall tan(angle) more at the bottom of the
// stroke; the plate turns about its hinge), its stroke, and real runs: a gap thinner than a
// seed passes nothing, an open one passes seeds, every seed is accounted for, a clearance below
// zero runs and cuts the seeds the plate catches; and the LIGGGHTS dump reader's counting rule.
#include "clumpkit/dem/meter/seed_meter.hpp"
#include "clumpkit/dem/liggghts/seed_meter_liggghts.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump_file.hpp"
#include "support/run_command.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <numbers>

using namespace clumpkit;
using namespace clumpkit::dem;

namespace {

// Whether the point (x, z) of the plane y = 0 lies on a triangle of the wall.
bool covered(const MeshWall& w, double x, double z) {
  for (const auto& t : w.triangles) {
    const Eigen::Vector2d a(w.vertices[t[0]].x(), w.vertices[t[0]].z()), b(w.vertices[t[1]].x(), w.vertices[t[1]].z()),
        c(w.vertices[t[2]].x(), w.vertices[t[2]].z()), p(x, z);
    const auto side = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v, const Eigen::Vector2d& q) {
      return (v - u).x() * (q - u).y() - (v - u).y() * (q - u).x();
    };
    const double d1 = side(a, b, p), d2 = side(b, c, p), d3 = side(c, a, p);
    if ((d1 >= 0 && d2 >= 0 && d3 >= 0) || (d1 <= 0 && d2 <= 0 && d3 <= 0)) return true;
  }
  return false;
}

MeterConfig small_meter(double clearance_mm, double angle_deg) {
  MeterConfig c;
  c.clearance = clearance_mm * 1e-3;
  c.oscillation_angle_deg = angle_deg;
  c.seeds = 120;
  c.oscillations = 2;
  c.max_fill_time = 0.3;
  c.rest_speed = 0.05;
  c.threads = 1;  // ctest runs two tests at once on two cores
  return c;
}

}  // namespace

TEST(SeedMeter, ConfigReadsBackAndBadValuesNameTheirKey) {
  MeterConfig c;
  c.clearance = -0.004;
  c.seeds = 777;
  c.seed_seed.friction = 0.61;
  const MeterConfig back = parse_meter_config(meter_config_toml(c), "round trip");
  const shape::Clump clump = test::asymmetric_clump().clump;
  EXPECT_EQ(meter_fingerprint(back, clump), meter_fingerprint(c, clump));
  EXPECT_NE(meter_fingerprint(with_meter_value(c, "device.clearance", 0.005, "t"), clump), meter_fingerprint(c, clump));
  MeterConfig threads = c;
  threads.threads = 7;  // does not change a result
  EXPECT_EQ(meter_fingerprint(threads, clump), meter_fingerprint(c, clump));
  for (const auto& [text, says] : std::vector<std::pair<std::string, std::string>>{
           {"[device]\nclearence = 0.01\n", "unknown key"},
           {"[device]\nclearance = 0.5\n", "out of range"},
           {"[design]\nperiod = 0.03\n", "shorter than the stroke"},
           {"[design]\nhole_width = 0.02\n", "overlap"},
           {"[design]\nhole_width = 0.01\nhole_spacing = 0.015\n", "do not fit the plate's width"},
           {"[design]\npivot_to_wall = 0.057\n", "leaves no tongue"},
           {"[device]\nclearance = -0.02\noscillation_angle_deg = 10\n", "the holes never open"},
           {"[run]\nseeds = 3\n", "out of range"}}) {
    try {
      parse_meter_config(text, "m.toml");
      ADD_FAILURE() << text << " was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(with_meter_value(c, "clearance", 0.01, "--sweep"), Error);  // not SECTION.KEY
}

TEST(SeedMeter, HolesOpenToTheClearanceAtRestAndMoreAtTheBottomOfTheStroke) {
  MeterConfig c;
  c.clearance = 0.004;
  const MeterGeometry g = meter_geometry(c, 0.002, 0.03);
  const double W = c.plate_width, h1 = 0.5 * (W - c.hole_spacing), h2 = 0.5 * (W + c.hole_spacing);
  for (double x : {h1, h2}) {
    EXPECT_FALSE(covered(g.front, x, 0.5 * c.clearance)) << "a hole at x = " << x;
    EXPECT_FALSE(covered(g.front, x, -0.010));  // below the plate's rest level: opened as it swings down
    EXPECT_TRUE(covered(g.front, x, c.clearance + 1e-4));  // above the hole's upper edge
  }
  EXPECT_TRUE(covered(g.front, 0.5 * W, 0.5 * c.clearance));  // the wall between the holes
  EXPECT_TRUE(covered(g.front, 0.2e-3, 0.5 * c.clearance));   // beside them
  // The stroke: 0 at rest, -angle at the bottom after the opening time, back after the return.
  const auto p = plate_angle_profile(c, 0.5);
  MeshWall plate = g.plate;
  plate.motion.angle_profile = p;
  EXPECT_DOUBLE_EQ(plate.motion.angle(0.5 + c.opening_time), -c.angle());
  EXPECT_NEAR(plate.motion.angle(0.5 + c.opening_time + c.return_time), 0, 1e-15);
  EXPECT_NEAR(plate.motion.angle(0.5 + c.period + 0.5 * c.opening_time), -0.5 * c.angle(), 1e-12);
  move_wall(plate, 0.5 + c.opening_time);
  double tongue_end = INFINITY, hinge = -INFINITY;
  for (const auto& v : plate.vertices) {
    if (v.y() > 0) tongue_end = std::min(tongue_end, v.z());
    if (std::abs(v.y() + c.pivot_to_wall) < 1e-12 && v.z() > -1e-9) hinge = std::max(hinge, v.z());
  }
  EXPECT_NEAR(tongue_end, -c.plate_length * std::sin(c.angle()) - c.plate_thickness * std::cos(c.angle()), 1e-9);
  EXPECT_NEAR(hinge, 0, 1e-12);  // the hinge's edge stays where it is
  EXPECT_LT(g.sensor_z, tongue_end);
}

TEST(SeedMeter, AGapThinnerThanASeedPassesNothingAndAnOpenOnePassesSeeds) {
  const shape::Clump clump = shape::read_clump_file(test::source_path("examples/sesame9.json")).clump;
  // At 10° the plate's face drops 47 tan 10° = 8.29 mm at the wall: a clearance of -7.6 mm opens
  // the holes by 0.69 mm at most, thinner than any seed (0.9 mm thick, the smallest class 0.94 of it).
  const MeterResult shut = run_meter(small_meter(-7.6, 10), clump);
  EXPECT_EQ(shut.passed, 0);
  EXPECT_EQ(shut.mean, 0);
  EXPECT_EQ(shut.left_in_hopper + shut.outside + shut.passed + shut.cut, shut.seeds);
  const MeterResult open = run_meter(small_meter(13, 20), clump);
  EXPECT_GT(open.passed, 0) << open.notes.size();
  int counted = 0;
  for (int k : open.counts) counted += k;
  EXPECT_LE(counted + open.leaked_during_fill, open.passed);
  EXPECT_EQ(open.left_in_hopper + open.outside + open.passed + open.cut, open.seeds);
  double mass = 0;
  for (double m : open.masses) mass += m;
  EXPECT_NEAR(open.flow_g_per_min, mass * 1e3 * 60 / (2 * 0.17), 1e-9);  // counted mass over 2 periods of 0.17 s
  EXPECT_NEAR(open.seeding_kg_per_ha, mass / (2 * 0.17) / ((8 / 3.6) * 0.1) * 1e4, 1e-9);  // kg/m^2 at 8 km/h and 0.1 m rows, x 1e4
}

TEST(SeedMeter, ABelowZeroClearanceRunsAndTheSeedsThePlateCatchesAreCut) {
  const shape::Clump clump = shape::read_clump_file(test::source_path("examples/sesame9.json")).clump;
  // cl -5 mm at 20°: the holes are shut at rest and open by 47 tan 20° - 5 = 12.1 mm at the
  // bottom; the rising plate closes them on the seeds in them (a prescribed stroke used to stop
  // the run with an overlap beyond the blow-up limit).
  MeterConfig c = small_meter(-5, 20);
  const MeterResult r = run_meter(c, clump);
  EXPECT_EQ(r.left_in_hopper + r.outside + r.passed + r.cut, r.seeds);
  ASSERT_EQ(r.cut_counts.size(), 2u);
  EXPECT_EQ(r.cut_counts[0] + r.cut_counts[1] + r.cut_during_fill, r.cut);
  EXPECT_EQ(r.cut_during_fill, 0);  // the fill presses nothing into a wall that far
  EXPECT_GT(r.cut, 0);              // (120 seeds, 2 oscillations: 3 cut, none past the sensor yet)
}

TEST(SeedMeter, ADumpOfTheSensorCountsEachWholeSeedOnceBelowIt) {
  shape::Clump clump;  // two equal spheres, 1 mm apart in z
  clump.spheres = {{{0, 0, -0.5e-3}, 0.5e-3}, {{0, 0, 0.5e-3}, 0.5e-3}};
  clump.density = 1000;
  clump.union_unit.volume = 1;  // mass() = 1000 kg: the test reads the mass ratio, not the value
  const auto dir = test::scratch_dir();
  const auto frame = [](long step, const std::string& rows, int n) {
    return fmt::format("ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n-1 1\nITEM: ATOMS id id_multisphere z radius\n{}",
                       step, n, rows);
  };
  // Sensor at z = 0. Body 7: whole, centre above (0.0004), then below (-0.0002): counted at step 200.
  // Body 9: only one sphere in the dump at step 200 (the other above the band), whole at 300.
  // Body 7 again at 300: counted once. Body 11: scaled 1.1, whole and below at 300.
  std::string text = frame(100, "1 7 -0.0001 0.0005\n2 7 0.0009 0.0005\n", 2);
  text += frame(200, "1 7 -0.0007 0.0005\n2 7 0.0003 0.0005\n3 9 -0.0004 0.0005\n", 3);
  text += frame(300, "1 7 -0.002 0.0005\n2 7 -0.001 0.0005\n3 9 -0.0009 0.0005\n4 9 0.0001 0.0005\n5 11 -0.003 0.00055\n6 11 -0.0019 0.00055\n", 6);
  std::ofstream(dir / "crossings.dump") << text;
  const DumpCrossings got = read_dump_crossings(dir / "crossings.dump", clump, 0.0, 1e-5);
  ASSERT_EQ(got.events.size(), 3u);
  EXPECT_EQ(got.events[0].body, 7u);
  EXPECT_DOUBLE_EQ(got.events[0].time, 200 * 1e-5);
  EXPECT_EQ(got.events[1].body, 9u);
  EXPECT_DOUBLE_EQ(got.events[1].time, 300 * 1e-5);
  EXPECT_EQ(got.events[2].body, 11u);
  EXPECT_NEAR(got.masses[2] / got.masses[0], 1.1 * 1.1 * 1.1, 1e-12);  // m ~ s^3
  std::ofstream(dir / "bad.dump") << frame(100, "1 7 oops 0.0005\n", 1);
  EXPECT_THROW(read_dump_crossings(dir / "bad.dump", clump, 0.0, 1e-5), Error);
}
