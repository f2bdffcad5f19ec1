// The real binary: clumpkit export and import, end to end, and their bad input.
#include "clumpkit/shape/clump_file.hpp"
#include "support/run_command.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

#include <fstream>

using namespace clumpkit;
using test::run_clumpkit;

namespace {
const auto q = test::shell_quote;
std::filesystem::path clump_file(const std::filesystem::path& dir) {
  shape::ClumpDocument d;
  d.clump = shape::canonical_clump({{{0, 0, 0}, 0.5e-3}, {{0.6e-3, 0.1e-3, 0}, 0.4e-3}, {{-0.5e-3, 0, 0.2e-3}, 0.3e-3}});
  d.clump.density = 1100;
  shape::write_clump_file(dir / "c.json", d);
  return dir / "c.json";
}
}  // namespace

TEST(CliExport, AllTargets) {
  const auto dir = test::scratch_dir();
  const auto r = run_clumpkit("export " + q(clump_file(dir)) + " --to all -o " + q(dir / "out"));
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"c.multisphere", "c.liggghts", "c.mol", "c.infile", "c.lammps", "c_yade.py", "c_yade.txt",
                        "c_edem.txt", "c_pfc.p3dat", "c_mercurydpm/Clump/Clump.txt", "c_mercurydpm/Inertia/TOI.txt",
                        "c_chrono.py", "c_demengine.csv", "c_demengine.cpp", "c.clu", "c.csv", "c.vtp", "c_union.stl"})
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / f)) << f;
  EXPECT_NE(r.out.find("wrote 21 files for 12 targets"), std::string::npos) << r.out;
}

TEST(CliExport, SizeFamilyAndImportRoundTrip) {
  const auto dir = test::scratch_dir();
  auto r = run_clumpkit("export " + q(clump_file(dir)) + " --to csv --sizes normal:1,0.1,3 -o " + q(dir / "fam"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "fam" / "c_sizes.txt"));
  for (const char* f : {"c_size1.csv", "c_size2.csv", "c_size3.csv"}) EXPECT_TRUE(std::filesystem::exists(dir / "fam" / f)) << f;
  // Two classes of nearly one scale (rounded alike to 4 digits) keep files of their own.
  r = run_clumpkit("export " + q(dir / "c.json") + " --to liggghts --sizes 1.00001,1.00002 -o " + q(dir / "near"));
  ASSERT_EQ(r.status, 0) << r.err;
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "near")) files += e.is_regular_file();
  EXPECT_EQ(files, 6u);  // two templates, their two include files, the size list and the family's distribution
  EXPECT_NE(r.out.find("wrote 6 files"), std::string::npos) << r.out;  // what is on disk, no more
  r = run_clumpkit("export " + q(dir / "c.json") + " --to liggghts -o " + q(dir / "lig"));
  ASSERT_EQ(r.status, 0) << r.err;
  r = run_clumpkit("import " + q(dir / "lig" / "c.multisphere") + " --from liggghts --density 1100 -o " +
                   q(dir / "back.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto a = shape::read_clump_file(dir / "c.json"), b = shape::read_clump_file(dir / "back.json");
  ASSERT_EQ(a.clump.spheres.size(), b.clump.spheres.size());
  for (std::size_t i = 0; i < a.clump.spheres.size(); ++i) {
    EXPECT_EQ(a.clump.spheres[i].centre, b.clump.spheres[i].centre);
    EXPECT_EQ(a.clump.spheres[i].radius, b.clump.spheres[i].radius);
  }
  // Same union, integrated in two frames: equal within the stated error bounds.
  EXPECT_NEAR(b.clump.mass() / a.clump.mass(), 1, a.clump.union_unit.relative_error + b.clump.union_unit.relative_error);
}

TEST(CliExport, LammpsImportTakesTheMoleculeFilesMass) {
  const auto dir = test::scratch_dir();
  auto r = run_clumpkit("export " + q(clump_file(dir)) + " --to lammps -o " + q(dir / "lmp"));
  ASSERT_EQ(r.status, 0) << r.err;
  r = run_clumpkit("import " + q(dir / "lmp" / "c.mol") + " --from lammps -o " + q(dir / "back.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("from the molecule file's header (units si)"), std::string::npos) << r.out;
  const auto a = shape::read_clump_file(dir / "c.json"), b = shape::read_clump_file(dir / "back.json");
  EXPECT_NEAR(b.clump.mass() / a.clump.mass(), 1, 1e-12);  // not 1000 kg/m^3 assumed
  // --density wins, and the disagreement with the header is said.
  r = run_clumpkit("import " + q(dir / "lmp" / "c.mol") + " --from lammps --density 900 -o " + q(dir / "b900.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("the molecule file's header says"), std::string::npos) << r.out;
  EXPECT_EQ(shape::read_clump_file(dir / "b900.json").clump.density, 900);
  // A fitted clump (whose file also carries its mesh frame) comes back bit for bit.
  r = run_clumpkit("export " + q(test::source_path("examples/sesame9.json")) + " --to lammps -o " + q(dir / "s9"));
  ASSERT_EQ(r.status, 0) << r.err;
  r = run_clumpkit("import " + q(dir / "s9" / "sesame9.mol") + " --from lammps -o " + q(dir / "s9.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto s9 = shape::read_clump_file(test::source_path("examples/sesame9.json"));
  const auto s9_back = shape::read_clump_file(dir / "s9.json");
  ASSERT_EQ(s9.clump.spheres.size(), s9_back.clump.spheres.size());
  for (std::size_t i = 0; i < s9.clump.spheres.size(); ++i) {
    EXPECT_EQ(s9.clump.spheres[i].centre, s9_back.clump.spheres[i].centre) << i;
    EXPECT_EQ(s9.clump.spheres[i].radius, s9_back.clump.spheres[i].radius) << i;
  }
  EXPECT_EQ(test::read_json(test::source_path("examples/sesame9.json"))["spheres"], test::read_json(dir / "s9.json")["spheres"]);
  // A length unit no LAMMPS unit style has: the header is not used, and the note says why.
  r = run_clumpkit("import " + q(dir / "lmp" / "c.mol") + " --from lammps --units mm -o " + q(dir / "mm.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("no LAMMPS unit style has lengths in mm"), std::string::npos) << r.out;
}

TEST(CliExport, BadInput) {
  const auto dir = test::scratch_dir();
  const auto good = clump_file(dir);
  test::write_text(dir / "trunc.json", "{\"format\": \"clumpkit-clump\", \"vers");
  test::write_text(dir / "newer.json", R"({"format": "clumpkit-clump", "version": 3, "spheres": [[0, 0, 0, 1]]})");
  test::write_text(dir / "negative.json", R"({"format": "clumpkit-clump", "version": 1, "spheres": [[0, 0, 0, -1]]})");
  test::write_text(dir / "nan.json", R"({"format": "clumpkit-clump", "version": 1, "spheres": [[0, 0, NaN, 1]]})");
  const std::pair<std::string, std::string> cases[] = {
      {"export " + q(dir / "trunc.json") + " --to csv -o " + q(dir / "x"), "truncated"},
      {"export " + q(dir / "newer.json") + " --to csv -o " + q(dir / "x"), "newer"},
      {"export " + q(dir / "negative.json") + " --to csv -o " + q(dir / "x"), "must be positive"},
      {"export " + q(dir / "nan.json") + " --to csv -o " + q(dir / "x"), "not valid JSON"},
      {"export " + q(good) + " --to rocky -o " + q(dir / "x"), "unknown export target 'rocky'"},
      {"export " + q(good) + " --to csv --scale -1 -o " + q(dir / "x"), "--scale must be a length scale factor from 1e-06"},
      {"export " + q(good) + " --to csv --sizes normal:1,2 -o " + q(dir / "x"), "--sizes normal"},
      {"export " + q(good) + " --to csv -o /proc/clumpkit-no", "cannot write"},
      {"import " + q(dir / "trunc.json") + " --from edem -o " + q(dir / "x" / "y.json"), "unknown import format"},
  };
  for (const auto& [args, message] : cases) {
    SCOPED_TRACE(args);
    const auto r = run_clumpkit(args);
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "x"));
  }
}
