// Piles handed to another machine (`clumpkit calibrate --collect`): run_pile_jobs writes each
// pile's LIGGGHTS deck and runs nothing; a deck run elsewhere (here: by hand, with mpirun, as a
// cluster job would) is read back into a finished pile the next time; a deck whose dumps belong to
// another config is not read, but written again.
#include "clumpkit/dem/piling/piling.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump_file.hpp"
#include "clumpkit/study/pile_jobs.hpp"
#include "support/run_command.hpp"
#include "support/test_meshes.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

using namespace clumpkit;
using namespace clumpkit::study;

TEST(PileHandOff, DecksWrittenHereRunElsewhereAndComeBackAsPiles) {
  if (std::system("command -v liggghts >/dev/null 2>&1 && command -v mpirun >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "liggghts or mpirun is not installed (scripts/install-deps installs them)";
  dem::PilingConfig c = dem::quick_piling_config();
  c.scale = 0.15;
  c.size_sd = 0;
  const shape::Clump clump = shape::read_clump_file(test::source_path("examples/sesame9.json")).clump;
  const auto dir = test::scratch_dir();
  std::vector<PileJob> jobs(2);
  for (int k = 0; k < 2; ++k) {
    jobs[k].config = c;
    jobs[k].config.seed = static_cast<std::uint64_t>(k + 1);
    jobs[k].clump = &clump;
    jobs[k].dir = dir / fmt::format("pile{}", k + 1);
    jobs[k].label = fmt::format("pile {}", k + 1);
  }
  const PileJobOptions hand_off{.engine = dem::PilingEngine::liggghts, .processes = 1, .frames = false, .jobs = 1, .hand_off = true, .progress = {}};
  auto r = run_pile_jobs(jobs, hand_off);
  for (int k = 0; k < 2; ++k) {
    EXPECT_TRUE(r[k].pending);
    EXPECT_FALSE(r[k].failed);
    EXPECT_TRUE(std::filesystem::exists(jobs[k].dir / "liggghts" / "in.piling"));
    EXPECT_FALSE(std::filesystem::exists(jobs[k].dir / "result.json"));
  }
  write_run_decks_script(dir, {jobs[0].dir / "liggghts"}, 1);
  ASSERT_EQ(std::system(("sh '" + (dir / "run-decks.sh").string() + "' > /dev/null").c_str()), 0);  // the cluster, for pile 1
  r = run_pile_jobs(jobs, hand_off);
  EXPECT_FALSE(r[0].pending);
  EXPECT_FALSE(r[0].failed) << (r[0].notes.empty() ? "" : r[0].notes.back());
  EXPECT_GT(r[0].particles, 10);
  EXPECT_GT(r[0].bulk_density, 300);
  EXPECT_LT(r[0].bulk_density, 800);
  EXPECT_TRUE(std::filesystem::exists(jobs[0].dir / "result.json"));
  EXPECT_TRUE(r[1].pending);  // its deck has not run
  // Pile 2's deck "ran" with pile 1's dumps, then pile 2's config changed: not read, written again.
  for (const char* f : {"fill.dump", "final.dump", "log.liggghts"})
    std::filesystem::copy_file(jobs[0].dir / "liggghts" / f, jobs[1].dir / "liggghts" / f);
  jobs[1].config.seed_seed.friction = 0.4;
  r = run_pile_jobs(jobs, hand_off);
  EXPECT_TRUE(r[1].pending);
  EXPECT_FALSE(std::filesystem::exists(jobs[1].dir / "liggghts" / "final.dump"));
  EXPECT_FALSE(r[0].pending);  // reused from its result.json
  EXPECT_THROW(run_pile_jobs(jobs, {.engine = dem::PilingEngine::native, .processes = 1, .frames = false, .jobs = 1, .hand_off = true, .progress = {}}), Error);
}
