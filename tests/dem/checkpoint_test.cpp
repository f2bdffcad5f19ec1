// Checkpoints (checkpoint.hpp): a world and its run cursor come back bit for bit, so the resumed
// run goes on exactly as the uninterrupted one; a missing, truncated, damaged, foreign or older
// file is refused with its name and the fix.
#include "clumpkit/dem/engine/checkpoint.hpp"
#include "clumpkit/dem/engine/neighbour_list.hpp"
#include "clumpkit/dem/engine/step.hpp"
#include "support/clump_pour.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

#include <filesystem>

using namespace clumpkit;
using namespace clumpkit::dem;

namespace {

World pour() { return test::stepped_pour(200, 7, 10e-3, 0); }  // the same inputs, not yet stepped

RunCursor cursor() {
  RunCursor c;
  c.next_output = 0.0125;
  c.frame_times = {0, 0.005, 0.01};
  c.batches_done = {3, 0, 1};
  return c;
}

}  // namespace

TEST(Checkpoint, AResumedRunGoesOnBitForBit) {
  World whole = test::stepped_pour(200, 7, 10e-3, 10000);  // a settling bed: contacts with history
  ASSERT_GT(contact_count(whole), 30u);
  const auto file = test::scratch_dir() / "cp.bin";
  write_checkpoint(file, whole, cursor(), "pour 7");
  EXPECT_TRUE(checkpoint_is_current(file));

  World resumed = pour();  // the same inputs, a fresh state
  RunCursor back;
  read_checkpoint(file, resumed, back, "pour 7");
  EXPECT_EQ(back.next_output, 0.0125);
  EXPECT_EQ(back.frame_times, cursor().frame_times);
  EXPECT_EQ(back.batches_done, cursor().batches_done);
  EXPECT_EQ(resumed.time, whole.time);
  EXPECT_EQ(resumed.next_body_id, whole.next_body_id);
  EXPECT_EQ(contact_histories(resumed).size(), contact_histories(whole).size());
  for (int s = 0; s < 2000; ++s) step(whole), step(resumed);
  ASSERT_EQ(resumed.bodies.size(), whole.bodies.size());
  for (std::size_t k = 0; k < whole.bodies.size(); ++k) {
    EXPECT_EQ(resumed.bodies[k].x, whole.bodies[k].x) << k;
    EXPECT_EQ(resumed.bodies[k].v, whole.bodies[k].v) << k;
    EXPECT_EQ(resumed.bodies[k].q.coeffs(), whole.bodies[k].q.coeffs()) << k;
    EXPECT_EQ(resumed.bodies[k].L, whole.bodies[k].L) << k;
    EXPECT_EQ(resumed.bodies[k].id, whole.bodies[k].id) << k;
  }
}

TEST(Checkpoint, ABadFileIsRefusedWithItsNameAndTheFix) {
  const auto dir = test::scratch_dir();
  const World w = test::stepped_pour(200, 7, 10e-3, 200);
  const auto good = dir / "cp.bin";
  write_checkpoint(good, w, cursor(), "pour 7");
  const std::string bytes = test::read_text(good);
  RunCursor c;
  World into = pour();

  test::expect_error([&] { read_checkpoint(dir / "none.bin", into, c, "pour 7"); }, "no checkpoint '");
  test::expect_error([&] { read_checkpoint(good, into, c, "pour 8"); }, "belongs to another run");

  test::write_text(dir / "short.bin", bytes.substr(0, bytes.size() / 2));
  test::expect_error([&] { read_checkpoint(dir / "short.bin", into, c, "pour 7"); }, "is damaged");

  std::string flipped = bytes;
  flipped[bytes.size() / 3] ^= 0x10;
  test::write_text(dir / "flipped.bin", flipped);
  test::expect_error([&] { read_checkpoint(dir / "flipped.bin", into, c, "pour 7"); }, "flipped.bin' is damaged");

  std::string older = bytes;
  older[7] = '5';  // the format before this one
  test::write_text(dir / "older.bin", older);
  EXPECT_FALSE(checkpoint_is_current(dir / "older.bin"));
  test::expect_error([&] { read_checkpoint(dir / "older.bin", into, c, "pour 7"); }, "written by an older clumpkit");

  test::write_text(dir / "text.bin", "time,x,y,z\n0,1,2,3\n");
  EXPECT_FALSE(checkpoint_is_current(dir / "text.bin"));
  test::expect_error([&] { read_checkpoint(dir / "text.bin", into, c, "pour 7"); }, "is not a clumpkit checkpoint");

  EXPECT_EQ(test::read_text(good), bytes);  // reading never touches the file
}
