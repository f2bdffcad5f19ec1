// Hostile but fair input (issue 18): each case is the command that crashed, hung or accepted
// nonsense, and what it must do now: `error: ...` naming the problem, exit 1, in well under a
// second, and no output file.
#include "clumpkit/hash.hpp"
#include "support/run_command.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdint>
#include <filesystem>
#include <cstring>

using namespace clumpkit;
using test::run_clumpkit;

namespace {

const auto q = test::shell_quote;

// A binary little-endian PLY of the unit tetrahedron, optionally with a bad index or a header
// that claims more vertices than it holds.
std::string binary_ply(int bad_index = -1, long claimed_vertices = 4) {
  const float v[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  std::int32_t f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  if (bad_index >= 0) f[3][2] = bad_index;
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(claimed_vertices) +
                  "\nproperty float x\nproperty float y\nproperty float z\nelement face 4\n"
                  "property list uchar int vertex_indices\nend_header\n";
  s.append(reinterpret_cast<const char*>(v), sizeof v);
  for (const auto& face : f) {
    s.push_back(3);
    s.append(reinterpret_cast<const char*>(face), sizeof face);
  }
  return s;
}

std::string cube_stl() {
  const double v[8][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  std::string s = "solid c\n";
  for (const auto& t : f) {
    s += "facet normal 0 0 0\nouter loop\n";
    for (int k : t) s += "vertex " + std::to_string(v[k][0]) + " " + std::to_string(v[k][1]) + " " + std::to_string(v[k][2]) + "\n";
    s += "endloop\nendfacet\n";
  }
  return s + "endsolid c\n";
}

// Exit `status` (1: bad input; 2: a usage error, an option's value refused by CLI11) with
// `error:` and the expected words on stderr.
void expect_refused(const std::string& args, const std::string& words, int status = 1) {
  SCOPED_TRACE(args);
  const auto r = run_clumpkit(args);
  EXPECT_EQ(r.status, status) << r.out << r.err;
  EXPECT_NE(r.err.find("error:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(words), std::string::npos) << r.err;
}

// A number option given NaN: refused by the option itself before any work (a usage error).
void expect_nan_refused(const std::string& command, const std::string& option) {
  expect_refused(command + " " + option + " nan", option + ": 'nan' is not a finite number", 2);
}

// Writes `text` with its first `from` replaced by `to` to `path` (a hand edit of a good file).
void write_edited(std::string text, const std::string& from, const std::string& to, const std::filesystem::path& path) {
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  test::write_text(path, text);
}

}  // namespace

TEST(BadInput, BrokenMeshFilesAreRefusedNotCrashedOn) {
  const auto dir = test::scratch_dir();
  const std::string good = binary_ply();
  test::write_text(dir / "truncated.ply", good.substr(0, good.size() - 20));
  test::write_text(dir / "bad_index.ply", binary_ply(99));
  test::write_text(dir / "claims.ply", binary_ply(-1, 100000000));
  test::write_text(dir / "truncated.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0");
  test::write_text(dir / "short_face.off",
                   "OFF\n4 4 0\n0.000000000 0.000000000 0.0000000000\n1.0000000000 0.0000000000 0.0000000\n"
                   "0.00000000 1.000000000 0.00000000\n0.0000000 0.0000000 1.0000000\n3 0 2 1\n3 0 1 3\n3 0");
  test::write_text(dir / "good.ply", good);
  ASSERT_EQ(run_clumpkit("mesh info " + q(dir / "good.ply")).status, 0);
  expect_refused("mesh info " + q(dir / "truncated.ply"), "corrupt or truncated");
  expect_refused("mesh info " + q(dir / "bad_index.ply"), "out of range");
  expect_refused("mesh check " + q(dir / "claims.ply"), "header states 100000000 vertices");
  expect_refused("mesh info " + q(dir / "truncated.off"), "truncated");
  expect_refused("mesh info " + q(dir / "short_face.off"), "face 3 lists 1 of its 3 vertices");
}

TEST(BadInput, RepairOptionsThatWouldCollapseOrExhaustTheMachineAreRefused) {
  const auto dir = test::scratch_dir();
  test::write_text(dir / "cube.stl", cube_stl());
  test::write_text(dir / "tri.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                                    "endloop\nendfacet\nendsolid t\n");
  const std::string out = " -o " + q(dir / "out.stl");
  expect_refused("mesh repair " + q(dir / "cube.stl") + " --weld 100" + out, "would collapse the mesh");
  expect_refused("mesh repair " + q(dir / "cube.stl") + " --weld 2" + out, "would collapse the mesh");
  expect_refused("mesh repair " + q(dir / "cube.stl") + " --weld -1" + out, "finite distance >= 0");
  expect_refused("mesh repair " + q(dir / "tri.stl") + " --alpha 1e-9" + out, "triangles");
  expect_nan_refused("mesh repair " + q(dir / "tri.stl") + out, "--alpha");
  expect_refused("mesh repair " + q(dir / "tri.stl") + out, "open sheet");
  EXPECT_FALSE(std::filesystem::exists(dir / "out.stl"));
  // A weld below the shortest edge still works.
  EXPECT_EQ(run_clumpkit("mesh repair " + q(dir / "cube.stl") + " --weld 0.5" + out).status, 0);
}

TEST(BadInput, FitNumbersOutOfTheirKindsBoundsAreRefusedBeforeAnyWork) {
  const auto dir = test::scratch_dir();
  const std::string fit = "fit " + q(test::source_path("meshes/sesame.stl")) + " -n 2 -o " + q(dir / "f.json") + " ";
  for (const auto& [option, words] : std::vector<std::pair<std::string, std::string>>{
           {"--density -5", "--density must be a density"},
           {"--density 0", "--density must be a density"},
           {"--poisson 2", "--poisson must be a Poisson ratio"},
           {"--poisson 0.5", "--poisson must be a Poisson ratio"},
           {"--shear-modulus 0", "--shear-modulus must be a shear modulus"},
           {"--tolerance -1", "--tolerance must be a length >= 0"},
           {"--inertia-weight -1", "--inertia-weight must be a weight"},
           {"--min-radius 0", "--min-radius must be a positive length"},
           {"--mass 2.7", "has no unit"},
           {"--mass -2.7mg", "the mass of one particle"}})
    expect_refused(fit + option, words);
  for (const std::string option : {"--density", "--shear-modulus", "--tolerance", "--waviness-weight"}) expect_nan_refused(fit, option);
  EXPECT_FALSE(std::filesystem::exists(dir / "f.json"));
}

TEST(BadInput, ClumpFilesWithImpossibleValuesAreTheUsersErrorNamingTheKey) {
  const auto dir = test::scratch_dir();
  const std::string head = R"({"format": "clumpkit-clump", "version": 1, "spheres": [[0, 0, 0, 0.001]])";
  test::write_text(dir / "negative_mass.json", head + R"(, "particle_mass": -1e-6})");
  test::write_text(dir / "negative_g.json", head + R"(, "time_step": {"material": {"shear_modulus": -5}}})");
  test::write_text(dir / "overflow.json", head + R"(, "particle_mass": 1e400})");
  test::write_text(dir / "density.json", head + R"(, "mass_properties": {"density": 0}})");
  std::filesystem::create_directories(dir / "a_directory");
  expect_refused("info " + q(dir / "negative_mass.json"), "particle_mass must be the mass of one particle");
  expect_refused("info " + q(dir / "negative_g.json"), "time_step.material.shear_modulus must be a shear modulus");
  expect_refused("info " + q(dir / "overflow.json"), "cannot be read as JSON");
  expect_refused("info " + q(dir / "density.json"), "mass_properties.density must be a density");
  expect_refused("info " + q(dir / "a_directory"), "it is a directory");
  expect_refused("info /dev/zero", "not a regular file");
}

TEST(BadInput, OutputsNeverReplaceTheInputADeviceOrEachOther) {
  const auto dir = test::scratch_dir();
  std::filesystem::copy_file(test::source_path("meshes/sesame.stl"), dir / "copy.stl");
  const std::string before = test::read_text(dir / "copy.stl");
  const std::string fit = "fit " + q(dir / "copy.stl") + " -n 2 --volume-samples 2000 --surface-samples 300 -q ";
  expect_refused(fit + "-o " + q(dir / "copy.stl"), "is the input mesh");
  EXPECT_EQ(test::read_text(dir / "copy.stl"), before);
  expect_refused(fit + "-o " + q(dir / "p.svg"), "overwritten by its own .svg preview");
  expect_refused(fit + "-o /dev/full", "not a regular file");
  EXPECT_FALSE(std::filesystem::is_regular_file("/dev/full"));
  test::write_text(dir / "regfile", "x");
  expect_refused(fit + "-o " + q(dir / "regfile" / "o.json"), "is a file, not a directory");
  // Every writer keeps the command's inputs: import onto its own sphere list.
  test::write_text(dir / "s.csv", "x,y,z,r\n0,0,0,0.001\n0.001,0,0,0.001\n");
  expect_refused("import " + q(dir / "s.csv") + " --from csv -o " + q(dir / "s.csv"), "is an input of this command");
  EXPECT_EQ(test::read_text(dir / "s.csv"), "x,y,z,r\n0,0,0,0.001\n0.001,0,0,0.001\n");
}

TEST(BadInput, ConfigsThatWouldTripTomlPlusPlusAreRefusedFirst) {
  const auto dir = test::scratch_dir();
  const std::string pile = "pile " + q(test::source_path("examples/sesame9.json")) + " -o " + q(dir / "out") + " --config ";
  // Both found by fuzzing the scenario reader: an assertion in toml++'s parse_key, and an
  // unreachable branch in is_non_ascii_horizontal_whitespace (sanitizer builds only).
  test::write_text(dir / "header.toml", "[{imulation]\nseed = 1\n");
  test::write_text(dir / "bytes.toml", "\xc3\x8c[ss");
  test::write_text(dir / "control.toml", "[simulation]\nseed = 1\x01\n");
  expect_refused(pile + q(dir / "header.toml"), "is not a table header");
  expect_refused(pile + q(dir / "bytes.toml"), "non-ASCII byte");
  expect_refused(pile + q(dir / "control.toml"), "not UTF-8 text");
  expect_refused(pile + q(dir), "not a TOML file");
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "result.json"));
}

TEST(BadInput, ClumpsOfSpheresNoEngineCouldUseAreRefusedWhereverTheyEnter) {
  const auto dir = test::scratch_dir();
  // A 1e-30 m sphere beside a 1 mm one made `info` report a union larger than its spheres, `export
  // --to stl` overflow its point count and `run` print -9223372036854775808 steps.
  test::write_text(dir / "tiny.csv", "x,y,z,r\n0,0,0,1e-30\n0.001,0,0,0.001\n");
  test::write_text(dir / "far.csv", "x,y,z,r\n0,0,0,0.001\n10,0,0,0.001\n");
  test::write_text(dir / "tiny.json", R"({"format": "clumpkit-clump", "version": 1, "spheres": [[0, 0, 0, 1e-8], [0.001, 0, 0, 0.001]]})");
  expect_refused("import " + q(dir / "tiny.csv") + " --from csv -o " + q(dir / "t.json"), "of the largest");
  expect_refused("import " + q(dir / "far.csv") + " --from csv -o " + q(dir / "f.json"), "not one particle");
  expect_refused("info " + q(dir / "tiny.json"), "of the largest");
  expect_refused("export " + q(dir / "tiny.json") + " --to stl -o " + q(dir / "out"), "of the largest");
  EXPECT_FALSE(std::filesystem::exists(dir / "t.json"));
}

TEST(BadInput, SeedDimensionsAndCsvHeadersMeanWhatTheySay) {
  const auto dir = test::scratch_dir();
  const std::string seed = "mesh seed ellipsoid -o " + q(dir / "e.stl") + " ";
  expect_refused(seed + "--length 1e300", "--length (mm) must be a seed dimension");
  expect_refused(seed + "--length -1", "--length (mm) must be a seed dimension");
  expect_nan_refused(seed, "--length");
  expect_refused(seed + "--thickness 0", "--thickness (mm) must be a seed dimension");
  expect_refused(seed + "--rings 100000000", "--rings 100000000 is out of range");
  EXPECT_FALSE(std::filesystem::exists(dir / "e.stl"));
  // A CSV header names the columns in any order (r,x,y,z was read as x,y,z,r).
  test::write_text(dir / "rxyz.csv", "r,x,y,z\n0.001,0,0,0\n0.0008,0.001,0,0\n");
  auto r = run_clumpkit("import " + q(dir / "rxyz.csv") + " --from csv -o " + q(dir / "rxyz.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("radius 0.8 to 1 mm"), std::string::npos) << r.out;
  test::write_text(dir / "abcd.csv", "a,b,c,d\n0.001,0,0,0\n");
  expect_refused("import " + q(dir / "abcd.csv") + " --from csv -o " + q(dir / "abcd.json"), "has no column 'x'");
}

TEST(BadInput, ARunNoMachineFinishesIsRefusedBeforeAnyStep) {
  const auto dir = test::scratch_dir();
  std::string text = test::read_text(test::source_path("examples/impact.toml"));
  const auto at = text.find("duration = ");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find('\n', at) - at, "duration = 1e6");
  test::write_text(dir / "huge.toml", text);
  expect_refused("run " + q(dir / "huge.toml") + " -q -o " + q(dir / "out"), "steps (simulation.duration 1e+06 s");
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "checkpoint.bin"));
}

TEST(BadInput, ABodyBehindAPlaneWallIsNamedNotBlamedOnTheTimeStep) {
  const auto dir = test::scratch_dir();
  std::string text = test::read_text(test::source_path("examples/impact.toml"));
  const auto at = text.find("normal = [0, 0, 1]");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 18, "normal = [0, 0, -1]");  // the plate now faces down, away from the bead above it
  test::write_text(dir / "behind.toml", text);
  expect_refused("run " + q(dir / "behind.toml") + " -q -o " + q(dir / "out"), "body 0 starts behind plane wall 0");
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "checkpoint.bin"));
}

TEST(BadInput, AHandEditedClumpFileDoesNotShowTheOldSpheresMetrics) {
  const auto dir = test::scratch_dir();
  auto r = run_clumpkit("fit " + q(test::source_path("meshes/sesame.stl")) + " -n 3 --mass 2.7mg -q --volume-samples 3000 "
                        "--surface-samples 300 -o " + q(dir / "m3.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  r = run_clumpkit("info " + q(dir / "m3.json"));
  EXPECT_NE(r.out.find("\nprecision "), std::string::npos) << r.out;
  nlohmann::json j = test::read_json(dir / "m3.json");
  j["spheres"][0][3] = j["spheres"][0][3].get<double>() * 0.9;
  test::write_text(dir / "edited.json", j.dump());
  r = run_clumpkit("info " + q(dir / "edited.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.find("\nprecision "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("belonged to other spheres"), std::string::npos) << r.out;
}

TEST(BadInput, AKilledWritesTemporaryFileIsRemovedByTheNextWrite) {
  const auto dir = test::scratch_dir();
  // PID 2^22 + 1 is above Linux's pid_max limit (4194304): no such process can exist.
  test::write_text(dir / "s.json.tmp.4194305", "half a file");
  test::write_text(dir / "s.csv", "x,y,z,r\n0,0,0,0.001\n0.001,0,0,0.001\n");
  const auto r = run_clumpkit("import " + q(dir / "s.csv") + " --from csv -o " + q(dir / "s.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "s.json.tmp.4194305"));
  EXPECT_TRUE(std::filesystem::exists(dir / "s.json"));
}

TEST(BadInput, TheUnionSurfaceOfAClumpWithATinySphereStaysWithinItsResolution) {
  // A 1e-6 m sphere beside 1e-3 m ones asked the STL exporter for 1.6 GB; the resolution now
  // stops at a third of the largest sphere, and the export says so.
  const auto dir = test::scratch_dir();
  test::write_text(dir / "small.csv", "x,y,z,r\n0,0,0,1e-6\n0.001,0,0,0.001\n0.0015,0,0,0.0008\n");
  auto r = run_clumpkit("import " + q(dir / "small.csv") + " --from csv -o " + q(dir / "small.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  r = run_clumpkit("export " + q(dir / "small.json") + " --to stl -o " + q(dir / "out"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("smaller than a third of the largest"), std::string::npos) << r.err;
  EXPECT_LT(std::filesystem::file_size(dir / "out" / "small_union.stl"), 20'000'000u);
}

// What the fuzz harnesses found (fuzz/corpus/*: the inputs as found; the first byte of a mesh or
// import input picks the format in its harness, so it is dropped here).
TEST(BadInput, WhatFuzzingFoundIsRefusedWithTheReason) {
  const auto dir = test::scratch_dir();
  const auto without_first_byte = [&](const std::string& corpus_file, const std::string& name) {
    const std::string bytes = test::read_text(test::source_path("fuzz/corpus/" + corpus_file));
    test::write_text(dir / name, bytes.substr(1));
    return dir / name;
  };
  // assimp's PLY reader read on at the end of a file without end_header for ever (the corpus
  // input also has a garbled line, now refused first; this header has none).
  test::write_text(dir / "a.ply", "ply\nformat ascii 1.0\nelement vertex 0\n");
  expect_refused("mesh info " + q(dir / "a.ply"), "no end_header line");
  expect_refused("mesh info " + q(without_first_byte("mesh/ply-no-end-header.ply", "a2.ply")), "is not a PLY header line");
  // A garbled header line corrupted assimp's heap (ASan's own check failed in its quarantine).
  expect_refused("mesh info " + q(without_first_byte("mesh/ply-garbled-header.ply", "a3.ply")), "is not a PLY header line");
  // A broken face with no vertices made assimp's triangulation abort on an assertion (the face
  // line "f2 3 7" is now refused before assimp reads it; mesh_load still checks every format's faces).
  expect_refused("mesh info " + q(without_first_byte("mesh/assimp-ply-flags.ply", "b.ply")), "'f2' is not a list length");
  // A face list 888888888 long on a line of three numbers: assimp allocated 7 GB for it.
  expect_refused("mesh info " + q(without_first_byte("mesh/ply-list-length-beyond-line.ply", "b2.ply")),
                 "a list of 888888888 items, but the line holds 3 more numbers");
  // A LAMMPS atom id of 399999999999 overflowed an int.
  expect_refused("import --from lammps " + q(without_first_byte("import/lammps-huge-atom-id.mol", "c.mol")) + " -o " +
                     q(dir / "c.json"),
                 "is not a whole number from 1 to 1e9");
  EXPECT_FALSE(std::filesystem::exists(dir / "c.json"));
  // A dump naming a column twice was read past the end of its rows.
  test::write_text(dir / "d.dump", "ITEM: TIMESTEP\n0\nITEM: ATOMS id mol x y z radius x\n1 1 0.1 0.01 0.002 0.0005 0.1\n");
  expect_refused("repose " + q(dir / "d.dump"), "names column 'x' twice");
  // A body id beyond what a double holds exactly.
  test::write_text(dir / "e.dump", "ITEM: TIMESTEP\n0\nITEM: ATOMS id mol x y z radius\n1 1e300 0.1 0.01 0.002 0.0005\n");
  expect_refused("repose " + q(dir / "e.dump"), "body id 1e+300 is not a whole number");
}

TEST(BadInput, WhatCrashedHungOrEscapedAsInternalIsAnErrorNamingIt) {
  const auto dir = test::scratch_dir();
  const std::string clump = q(test::source_path("examples/sesame9.json"));
  // A table header of 30,000 characters overflowed the stack of the pre-check's std::regex (a
  // segfault of `run` and `pile --config`); the pre-check is one pass now, and valid long headers pass it.
  test::write_text(dir / "long.toml", "[" + std::string(30000, 'a') + "\nseed = 1\n");
  expect_refused("pile " + clump + " --config " + q(dir / "long.toml") + " -o " + q(dir / "p1"), "is not a table header");
  test::write_text(dir / "long-valid.toml", "[" + std::string(30000, 'a') + "]\nseed = 1\n");
  expect_refused("pile " + clump + " --config " + q(dir / "long-valid.toml") + " -o " + q(dir / "p2"), "aaaa");
  // --threads 100000 segfaulted inside libgomp: every whole-number option has its range (usage, exit 2).
  for (const std::string& args : {"pile " + clump + " --threads 100000", "pile " + clump + " --seed -5", "pile " + clump + " --threads -5",
                                  "fit " + q(test::source_path("meshes/sesame.stl")) + " -n 3 -o x.json --seed -1",
                                  "meter " + clump + " --frames -1", "meter " + clump + " --jobs 0",
                                  "study " + q(test::source_path("meshes/sesame.stl")) + " --counts 9 --calibrate-at -5"}) {
    SCOPED_TRACE(args);
    const auto r = run_clumpkit(args);
    EXPECT_EQ(r.status, 2) << r.out << r.err;
    EXPECT_NE(r.err.find("error:"), std::string::npos) << r.err;
  }
  // Densities and scales that were taken silently (a negative density ignored, mass inf written).
  for (const std::string bad : {"--density -5", "--density 1e300"})
    expect_refused("export " + clump + " --to csv " + bad + " -o " + q(dir / "e"), "--density must be a density of a solid");
  expect_nan_refused("export " + clump + " --to csv -o " + q(dir / "e"), "--density");
  expect_refused("export " + clump + " --to csv --scale 1e300 -o " + q(dir / "e"), "--scale must be a length scale factor");
  expect_refused("import " + q(test::source_path("examples/paper9.csv")) + " --from csv --density -5 -o " + q(dir / "i.json"),
                 "--density must be a density of a solid");
  for (const std::string until : {"nan", "-5"}) {
    const auto r = run_clumpkit("run " + q(test::source_path("examples/pour.toml")) + " --until " + until + " -o " + q(dir / "run"));
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("a time in seconds is a finite number >= 0"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "e"));
  // An OFF face naming a vertex past the file's passed as a valid closed solid.
  test::write_text(dir / "index.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 9\n");
  expect_refused("mesh check " + q(dir / "index.off"), "face 4 names vertex 9 and the file has vertices 0 to 3");
  // Samples whose statistics leave a double: boost::math's refusal of an infinite F escaped as
  // "internal" (exit 3); now refused naming the sample and the fix.
  expect_refused("compare 1:1e-300:5 1:1e300:5", "beyond what the tests can hold in a double");
  expect_refused("compare 1:1e-300:5 1:1e-290:5", "give the values in a unit that keeps them near 1");
  // A pipe where a sphere list was wanted blocked `import` for ever; a loop of links was "no such file".
  ASSERT_EQ(::mkfifo((dir / "fifo.txt").c_str(), 0600), 0);
  expect_refused("import " + q(dir / "fifo.txt") + " --from csv -o " + q(dir / "i.json"), "not a regular file");
  expect_refused("mesh info " + q(dir / "fifo.txt"), "not a regular file");
  std::filesystem::create_symlink(dir / "loop-a.stl", dir / "loop-b.stl");
  std::filesystem::create_symlink(dir / "loop-b.stl", dir / "loop-a.stl");
  expect_refused("mesh info " + q(dir / "loop-a.stl"), "symbolic links");
  expect_refused("info " + q(dir / "loop-a.stl"), "symbolic links");
  // `pile -o` onto a regular file let a std::filesystem error escape as "internal" (exit 3).
  test::write_text(dir / "a-file", "x");
  const auto r = run_clumpkit("pile " + clump + " --preset quick -o " + q(dir / "a-file" / "pile"));
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_EQ(r.err.find("internal"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("a-file"), std::string::npos) << r.err;
}

TEST(BadInput, ClumpFilesAreReadStrictly) {
  const auto dir = test::scratch_dir();
  const std::string spheres = R"("spheres": [[0, 0, 0, 0.001], [0.001, 0, 0, 0.001]])";
  const auto info = [&](const std::string& name, const std::string& body) {
    test::write_text(dir / name, body);
    return "info " + q(dir / name);
  };
  // A key twice (the last won), a NUL byte, a version past int (4294967297 was read as 1), and
  // sections of the wrong kind (ignored before) are refused with the key.
  expect_refused(info("twice.json", R"({"format": "clumpkit-clump", "version": 1, )" + spheres + ", " + spheres + "}"),
                 "names the key \"spheres\" twice");
  expect_refused(info("nul.json", std::string(R"({"format": "clumpkit-clump", "version": 1, )") + spheres + "}\n" + std::string(1, '\0') + "x"),
                 "holds a NUL byte");
  expect_refused(info("version.json", R"({"format": "clumpkit-clump", "version": 4294967297, )" + spheres + "}"),
                 "version 4294967297, newer than this clumpkit reads");
  expect_refused(info("notes.json", R"({"format": "clumpkit-clump", "version": 1, "notes": 5, )" + spheres + "}"),
                 "\"notes\" must be a list of strings");
  expect_refused(info("mass.json", R"({"format": "clumpkit-clump", "version": 1, "mass_properties": [1, 2], )" + spheres + "}"),
                 "\"mass_properties\" must be an object");
  // The same file without them reads.
  const auto r = run_clumpkit(info("good.json", R"({"format": "clumpkit-clump", "version": 1, )" + spheres + "}"));
  EXPECT_EQ(r.status, 0) << r.err;
}

TEST(BadInput, SphereListsOfOtherCodesAreReadColumnByColumn) {
  const auto dir = test::scratch_dir();
  const auto import = [&](const std::string& name, const std::string& text, const std::string& from) {
    test::write_text(dir / name, text);
    return "import " + q(dir / name) + " --from " + from + " -o " + q(dir / (name + ".json"));
  };
  // A LIGGGHTS fifth column (spheres_different_types) was dropped silently: now said; a sixth is refused.
  auto r = run_clumpkit(import("typed.txt", "0 0 0 0.001 2\n0.001 0 0 0.001 2\n", "liggghts"));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("fifth column (per-sphere atom types"), std::string::npos) << r.out;
  expect_refused(import("six.txt", "0 0 0 0.001 2 7\n", "liggghts"), "line 1: 6 columns where the format has 4");
  expect_refused(import("type.txt", "0 0 0 0.001 0.5\n", "liggghts"), "the fifth column '0.5' is not an atom type");
  // A LAMMPS molecule whose header says 3 atoms holding 2, and an atom id twice (the later won).
  const std::string coords = "Coords\n\n1 0 0 0\n2 0.001 0 0\n\nDiameters\n\n1 0.002\n2 0.002\n";
  expect_refused(import("three.mol", "# mol\n3 atoms\n\n" + coords, "lammps"), "the header says 3 atoms and the Coords section holds 2");
  expect_refused(import("twice.mol", "# mol\n2 atoms\n\nCoords\n\n1 0 0 0\n1 0.001 0 0\n\nDiameters\n\n1 0.002\n2 0.002\n", "lammps"),
                 "atom id 1 appears twice in Coords");
  EXPECT_EQ(run_clumpkit(import("good.mol", "# mol\n2 atoms\n\n" + coords, "lammps")).status, 0);
  // CSV: a column named twice, a `;`-separated file, a fifth column without a header, and numbers
  // beyond a double or below the radius bound, each named (all were "expected 4 numbers" or taken).
  expect_refused(import("xx.csv", "x,x,y,z,r\n0,0,0,0,1\n", "csv"), "the header 'x,x,y,z,r' names column 'x' twice");
  expect_refused(import("semi.csv", "x;y;z;r\n0;0;0;1\n", "csv"), "it looks ';'-separated; clumpkit reads commas");
  expect_refused(import("five.csv", "0,0,0,0.001,5\n", "csv"), "5 columns where the format has 4");
  expect_refused(import("huge.csv", "x,y,z,r\n0,0,0,1e400\n", "csv"), "'1e400' is beyond what a double holds");
  expect_refused(import("tiny.csv", "x,y,z,r\n0,0,0,1e-310\n", "csv"), "must be a sphere radius from 1e-07 to 10 m (got 1e-310)");
  // Extra columns under a header are picked out by name, text ones included.
  r = run_clumpkit(import("named.csv", "id,x,y,z,r\nseed-a,0,0,0,0.001\nseed-b,0.001,0,0,0.001\n", "csv"));
  EXPECT_EQ(r.status, 0) << r.err;
}

TEST(BadInput, ClumpLayoutsAndMetricsAreCheckedNotTakenAsTheyAre) {
  const auto dir = test::scratch_dir();
  const auto info = [&](const std::string& name, const std::string& spheres) {
    test::write_text(dir / name, R"({"format": "clumpkit-clump", "version": 1, "spheres": )" + spheres + "}");
    return "info " + q(dir / name);
  };
  // Two identical spheres double every contact force in an engine: refused.
  expect_refused(info("twin.json", "[[0, 0, 0, 0.001], [0, 0, 0, 0.001]]"), "spheres 0 and 1 are the same sphere");
  // Two separate parts and a sphere hidden inside another are valid, and said.
  auto r = run_clumpkit(info("apart.json", "[[0, 0, 0, 0.001], [0.01, 0, 0, 0.001]]"));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("the spheres form 2 separate groups"), std::string::npos) << r.out;
  r = run_clumpkit(info("inner.json", "[[0, 0, 0, 0.001], [0.0002, 0, 0, 0.0005]]"));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("sphere 1 lies wholly inside a larger sphere"), std::string::npos) << r.out;
  // Metrics outside their definitions' ranges, and record numbers that wrapped (1e300 shown as
  // -2147483648), are refused naming the key.
  std::string text = test::read_text(test::source_path("examples/sesame9.json"));
  const auto edit = [&](const std::string& from, const std::string& to, const std::string& name) {
    write_edited(text, from, to, dir / name);
    return "info " + q(dir / name);
  };
  expect_refused(edit("\"dice\": 0.77", "\"dice\": -3, \"x\": 0.77", "dice.json"), "metrics.dice is -3, outside the 0 to 1");
  expect_refused(edit("\"precision\": 0.63", "\"precision\": 5, \"x\": 0.63", "precision.json"), "metrics.precision is 5");
  expect_refused(edit("\"spheres\": 9\n", "\"spheres\": 1e300\n", "count.json"), "fit.spheres must be a whole number");
  // Metrics with no stamp (an older file, or one made by hand) are shown with a note saying so.
  r = run_clumpkit(edit("\"spheres_hash\"", "\"no_hash\"", "unstamped.json"));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("carry no spheres_hash"), std::string::npos) << r.out;
}

TEST(BadInput, ScenarioCountsSpeedsAndTablesAreCheckedBeforeAnyStep) {
  const auto dir = test::scratch_dir();
  const std::string pour = test::read_text(test::source_path("examples/pour.toml"));
  const auto scenario = [&](const std::string& from, const std::string& to, const std::string& name) {
    write_edited(pour, from, to, dir / name);
    return "run " + q(dir / name) + " -q -o " + q(dir / (name + ".out"));
  };
  // count = 1e7 hung (an all-pairs insertion), 2.5 ran as 2.
  expect_refused(scenario("count = 300", "count = 1e7", "c7.toml"), "bring the scenario to 1e+07 spheres, more than the 5e+06");
  expect_refused(scenario("count = 300", "count = 2.5", "c25.toml"), "bodies[0].count: 2.5 is not a whole number");
  // A region far too small for a million spheres fills and says how many fitted, in well under a minute.
  const auto r = run_clumpkit(scenario("count = 300", "count = 1000000", "c6.toml") + " --until 0");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("bodies fit in the region"), std::string::npos) << r.err;
  // Gravity 1e300 and a velocity of 1e10 m/s were blamed on the time step after step 1.
  expect_refused(scenario("gravity = [0, 0, -9.81]", "gravity = [0, 0, -1e300]", "g.toml"),
                 "simulation.gravity: its length 1e+300 m/s^2 is beyond a gravity");
  expect_refused(scenario("seed = 7", "seed = 7\nvelocity = [0, 0, -1e10]", "v.toml"), "bodies[0].velocity: its length 1e+10 m/s");
  // A speed within bounds but too fast for the soft seeds is blamed on the speed, not the time step.
  expect_refused(scenario("seed = 7", "seed = 7\nvelocity = [0, 0, -100]", "v100.toml"),
                 "bodies meet at up to about 100 m/s (the velocity of bodies[0]), and at that speed Hertz theory itself");
  // A table key given a value (`box = 5`) was ignored.
  test::write_text(dir / "box5.toml", "box = 5\n");
  expect_refused("pile " + q(test::source_path("examples/sesame9.json")) + " --config " + q(dir / "box5.toml") + " -o " + q(dir / "p"),
                 "box: must be a table");
}

TEST(BadInput, ACheckpointWithInsanePhysicsIsRefusedNotResumed) {
  const auto dir = test::scratch_dir();
  const std::string run = "run " + q(test::source_path("examples/impact.toml")) + " -q -o " + q(dir / "out");
  ASSERT_EQ(run_clumpkit(run + " --until 0.01").status, 0);
  const std::string good = test::read_text(dir / "out" / "checkpoint.bin");
  // An edit with the checksum recomputed: the bytes are "valid", the physics is not.
  const auto edited = [&](std::size_t at, double value) {
    std::string b = good;
    std::memcpy(b.data() + at, &value, sizeof value);
    const std::uint64_t sum = fnv1a(std::string_view(b.data(), b.size() - sizeof sum));
    std::memcpy(b.data() + b.size() - sizeof sum, &sum, sizeof sum);
    test::write_text(dir / "out" / "checkpoint.bin", b);
  };
  constexpr std::size_t time_at = 8 + 8, mass_at = 8 + 8 + 8 + 8 + 4 + 4 + 24 + 8 + 24 + 24 + 32 + 24;  // magic, owner, ...
  edited(mass_at, -1);
  expect_refused(run + " --resume", "body 0 with mass -1 kg");
  edited(time_at, 1e300);
  expect_refused(run + " --resume", "the time 1e+300 s, outside the run's 0 to 0.06 s");
  test::write_text(dir / "out" / "checkpoint.bin", good);
  EXPECT_EQ(run_clumpkit(run + " --resume").status, 0);
}
