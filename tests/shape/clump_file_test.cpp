#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump_file.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

#include <fstream>

using namespace clumpkit;
using namespace clumpkit::shape;

namespace {
using test::expect_error;

ClumpDocument reference_body() {
  ClumpDocument d;
  d.clump = canonical_clump({{{0, 0, 0}, 0.5}, {{0.6, 0, 0}, 0.5}, {{1.2, 0, 0}, 0.5}});
  d.clump.density = 1;
  return d;
}
}  // namespace

TEST(ClumpFile, RoundTripKeepsSpheresAndRecomputesMass) {
  const auto dir = test::scratch_dir();
  const ClumpDocument d = reference_body();
  write_clump_file(dir / "c.json", d);
  const ClumpDocument back = read_clump_file(dir / "c.json");
  ASSERT_EQ(back.clump.spheres.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_LT((back.clump.spheres[i].centre - d.clump.spheres[i].centre).norm(), 1e-12);
    EXPECT_EQ(back.clump.spheres[i].radius, d.clump.spheres[i].radius);
  }
  // The reference body of clump-metrics.md: V 1.352979, I_axis 0.144949, I_perp 0.506860.
  EXPECT_NEAR(back.clump.mass(), 1.352979, 1e-5);
  EXPECT_NEAR(back.clump.principal_moments[0], 0.144949, 2e-6);
  EXPECT_NEAR(back.clump.principal_moments[2], 0.506860, 5e-6);
  EXPECT_NEAR(back.clump.sum_unit.volume, 1.570796, 1e-6);
}

TEST(ClumpFile, BadFilesAreRefused) {
  const auto dir = test::scratch_dir();
  write_clump_file(dir / "good.json", reference_body());
  std::ifstream in(dir / "good.json");
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  test::write_text(dir / "truncated.json", text.substr(0, text.size() / 2));
  expect_error([&] { read_clump_file(dir / "truncated.json"); }, "not valid JSON");
  expect_error([&] { read_clump_file(dir / "missing.json"); }, "no such file");
  test::write_text(dir / "foreign.json", R"({"spheres": [[0, 0, 0, 1]]})");
  expect_error([&] { read_clump_file(dir / "foreign.json"); }, "not a clumpkit clump file");
  test::write_text(dir / "newer.json", R"({"format": "clumpkit-clump", "version": 99, "spheres": [[0, 0, 0, 1]]})");
  expect_error([&] { read_clump_file(dir / "newer.json"); }, "newer than this clumpkit reads");
  test::write_text(dir / "negative.json", R"({"format": "clumpkit-clump", "version": 1, "spheres": [[0, 0, 0, -1]]})");
  expect_error([&] { read_clump_file(dir / "negative.json"); }, "must be positive");
  test::write_text(dir / "nan.json", R"({"format": "clumpkit-clump", "version": 1, "spheres": [[0, null, 0, 1]]})");
  expect_error([&] { read_clump_file(dir / "nan.json"); }, "not a number");
  test::write_text(dir / "empty.json", R"({"format": "clumpkit-clump", "version": 1, "spheres": []})");
  expect_error([&] { read_clump_file(dir / "empty.json"); }, "non-empty list");
}

TEST(ClumpFile, UnwritableDirectoryLeavesNothing) {
  expect_error([] { write_clump_file("/nonexistent-dir/c.json", reference_body()); }, "does not exist");
  // The target is a directory: the write fails at the last step, and no temporary file is left.
  const auto dir = test::scratch_dir();
  std::filesystem::create_directory(dir / "c.json");
  EXPECT_THROW(write_clump_file(dir / "c.json", reference_body()), Error);
  std::vector<std::string> left;
  for (const auto& e : std::filesystem::directory_iterator(dir)) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"c.json"});
  EXPECT_TRUE(std::filesystem::is_empty(dir / "c.json"));
}
