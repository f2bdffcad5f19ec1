// The seed meter on both engines, same input (the 9-sphere sesame clump, 120 seeds, two
// oscillations at a clearance of 13 mm): our DEM and the LIGGGHTS deck we write. What must hold
// on LIGGGHTS: every seed inserted, the plate swung (seeds pass the sensor), each seed accounted
// for (in the hopper, in front of the wall, or counted), the tally read from its dump. The counts
// are printed side by side; 120 seeds and two strokes set them by a handful of seeds.
#include "clumpkit/dem/meter/seed_meter.hpp"
#include "clumpkit/dem/liggghts/seed_meter_liggghts.hpp"
#include "clumpkit/shape/clump_file.hpp"
#include "support/run_command.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

using namespace clumpkit;
using namespace clumpkit::dem;

TEST(MeterEngines, TinyMeterOnBothEnginesPassesSeedsAndAccountsForEach) {
  if (std::system("command -v liggghts >/dev/null 2>&1 && command -v mpirun >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "liggghts or mpirun is not installed (scripts/install-deps installs them)";
  MeterConfig c;
  c.clearance = 0.013;
  c.seeds = 120;
  c.oscillations = 2;
  c.max_fill_time = 0.3;
  c.rest_speed = 0.05;
  c.threads = 1;
  const shape::Clump clump = shape::read_clump_file(test::source_path("examples/sesame9.json")).clump;
  const auto dir = test::scratch_dir();
  const MeterResult ours = run_meter(c, clump);
  MeterControl control;
  control.dir = dir;
  const MeterResult lig = run_meter_liggghts(c, clump, {.dir = dir / "liggghts", .processes = 1}, control);
  std::printf("seeds past the sensor: clumpkit %d, LIGGGHTS %d; counted per oscillation: clumpkit %d %d, LIGGGHTS %d %d\n", ours.passed,
              lig.passed, ours.counts[0], ours.counts[1], lig.counts[0], lig.counts[1]);
  EXPECT_EQ(lig.seeds, 120);
  EXPECT_EQ(lig.spheres, 120 * 9);
  EXPECT_GT(lig.passed, 0);
  EXPECT_EQ(lig.left_in_hopper + lig.outside + lig.passed, lig.seeds);
  EXPECT_GT(lig.oscillation_start, 0.05);  // the fall and the quiet window at least
  EXPECT_GT(lig.simulated_seconds, lig.oscillation_start + 3 * c.period - 0.02);  // two oscillations and one period more
  EXPECT_TRUE(std::filesystem::exists(dir / "crossings.csv"));
  EXPECT_GT(ours.passed, 0);
}
