#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump_document.hpp"
#include "clumpkit/shape/clump_file.hpp"
#include "clumpkit/shape/fit_record.hpp"
#include "clumpkit/shape/mesh_properties.hpp"
#include "clumpkit/shape/seed_shapes.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

#include <fstream>

using namespace clumpkit;
using namespace clumpkit::shape;

namespace {
using test::expect_error;
using test::read_text;
using test::scratch_dir;
using test::write_text;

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

// A fit through the library records what `clumpkit fit` records, and the file gives it back.
TEST(ClumpFile, AFitsRecordAndItsMeshComeBackFromTheFile) {
  const Mesh m = make_seed(seed_defaults(SeedKind::sesame), {40, 24});
  FitOptions o;
  o.volume_samples = 8000;
  o.surface_samples = 800;
  o.seed = 7;
  const FitResult r = ClumpFitter(m, o).fit(6);
  ClumpDocument doc = make_clump_document(m, r.spheres, {}, {});
  doc.fit = fit_record(r, o);
  doc.source_mesh.path = "meshes/sesame.stl";
  doc.source_mesh.properties = mesh_properties(m);
  const auto file = scratch_dir() / "fit.json";
  write_clump_file(file, doc);
  const ClumpDocument back = read_clump_file(file);
  ASSERT_TRUE(back.fit.has_value());
  const FitRecord& f = *back.fit;
  EXPECT_EQ(f.spheres, 6);
  EXPECT_EQ(f.n, "6");
  EXPECT_EQ(f.seed, 7u);
  EXPECT_EQ(f.volume_samples, 8000);
  EXPECT_EQ(f.containment, Containment::inside);
  EXPECT_EQ(f.min_radius, r.min_radius);
  EXPECT_EQ(f.max_protrusion, r.max_protrusion);
  EXPECT_EQ(f.reach, r.reach);
  EXPECT_EQ(f.evaluations, r.evaluations);
  EXPECT_EQ(f.start_kept, r.start);
  ASSERT_EQ(f.stages.size(), r.stages.size());
  EXPECT_EQ(f.stages.back().objective, r.stages.back().objective);
  EXPECT_FALSE(f.target_reached.has_value());
  EXPECT_EQ(back.source_mesh.path, "meshes/sesame.stl");
  ASSERT_TRUE(back.source_mesh.properties.has_value());
  EXPECT_EQ(back.source_mesh.properties->volume, mesh_properties(m).volume);
  EXPECT_EQ(back.source_mesh.properties->principal.axes, mesh_properties(m).principal.axes);
  // A clump made by hand has neither.
  const auto hand = file.parent_path() / "hand.json";  // (files read are inputs: never written again)
  write_clump_file(hand, reference_body());
  EXPECT_FALSE(read_clump_file(hand).fit.has_value());
  EXPECT_TRUE(read_clump_file(hand).source_mesh.path.empty());
  // A hand edit that breaks a record's type is named, not a crash.
  const auto edited = file.parent_path() / "edited.json";
  std::string text = read_text(file);
  const std::size_t at = text.find("\"volume_samples\": 8000");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 22, "\"volume_samples\": \"many\"");
  write_text(edited, text);
  expect_error([&] { read_clump_file(edited); }, "fit.settings.volume_samples must be a whole number from -2147483648 to 2147483647 (got \"many\")");
}
