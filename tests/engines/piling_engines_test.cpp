// The piling test on both engines, same input (the 9-sphere sesame clump, one size, the quick
// preset at scale 0.15): our DEM and the LIGGGHTS deck we write. What must agree: the charge
// (seeds and bulk density of the struck fill), the conservation of seeds and the read-out path
// (LIGGGHTS' dump read as whole seeds with speeds). The angles are printed side by side; in a
// box this small they are set by a handful of seeds (docs/piling.md).
#include "clumpkit/dem/piling/piling.hpp"
#include "clumpkit/dem/piling/piling_readout.hpp"
#include "clumpkit/dem/liggghts/piling_liggghts.hpp"
#include "clumpkit/shape/clump_file.hpp"
#include "support/run_command.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

using namespace clumpkit;
using namespace clumpkit::dem;

TEST(PilingEngines, TinyBoxOnBothEnginesHoldsTheSameCharge) {
  if (std::system("command -v liggghts >/dev/null 2>&1 && command -v mpirun >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "liggghts or mpirun is not installed (scripts/install-deps installs them)";
  PilingConfig c = quick_piling_config();
  c.scale = 0.15;
  c.size_sd = 0;  // one template both ways
  const shape::Clump clump = shape::read_clump_file(test::source_path("examples/sesame9.json")).clump;
  const auto dir = test::scratch_dir();
  PilingControl native;
  native.dir = dir / "native";
  native.frames = false;
  const ReposeResult ours = run_piling(c, clump, native);
  LiggghtsOptions o;
  o.dir = dir / "liggghts";
  o.processes = 2;
  const ReposeResult lig = run_piling_liggghts(c, clump, o);
  std::printf("internal: clumpkit %.1f°, LIGGGHTS %.1f°; external: clumpkit %.1f°, LIGGGHTS %.1f°\n", ours.internal.mean_deg(),
              lig.internal.mean_deg(), ours.external.mean_deg(), lig.external.mean_deg());
  std::printf("fill: clumpkit %d seeds at %.0f kg/m3, LIGGGHTS %d seeds at %.0f kg/m3; simulated %.3f s vs %.3f s\n",
              ours.particles, ours.bulk_density, lig.particles, lig.bulk_density, ours.simulated_seconds, lig.simulated_seconds);
  EXPECT_TRUE(ours.came_to_rest);
  EXPECT_TRUE(lig.came_to_rest);
  EXPECT_NEAR(static_cast<double>(lig.particles) / ours.particles, 1, 0.15);
  EXPECT_NEAR(lig.bulk_density / ours.bulk_density, 1, 0.15);
  EXPECT_EQ(ours.spheres, 9 * ours.particles);
  EXPECT_EQ(lig.spheres % 9, 0);  // whole bodies only
  EXPECT_TRUE(std::filesystem::exists(o.dir / "in.piling"));
  // The read-out path: LIGGGHTS' final dump read as seeds (id_multisphere groups the spheres,
  // vx vy vz give the speeds), the same code as ours, the same d_eq and bins.
  const auto state = read_final_state(o.dir / "final.dump");
  EXPECT_EQ(lig.seeds_in_state, static_cast<int>(state.size() / 9));
  EXPECT_EQ(lig.seeds_in_state * 9, lig.spheres);
  EXPECT_EQ(ours.seeds_in_state, ours.particles);
  EXPECT_DOUBLE_EQ(lig.equivalent_diameter, ours.equivalent_diameter);
  EXPECT_NEAR(state_equivalent_diameter(state) / equivalent_diameter(clump), 1, 1e-6);  // whole seeds in the dump
  bool moving = false;
  for (const auto& s : state) moving = moving || s.speed > 0;
  EXPECT_TRUE(moving);  // velocities were read
  EXPECT_EQ(lig.sensitivity.size(), 9u);
  EXPECT_EQ(lig.drain_end, "moving_fraction");
}
