#include "clumpkit/dem/engine/checkpoint.hpp"
#include "clumpkit/dem/engine/insertion.hpp"
#include "clumpkit/dem/scenario/scenario.hpp"
#include "clumpkit/error.hpp"
#include "support/run_command.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <fstream>
#include <set>
#include <sstream>

using namespace clumpkit;
using namespace clumpkit::dem;

namespace {

const std::string base = R"(
[simulation]
duration = 0.01

[[material]]
name = "seed"
shear_modulus = 1e7
density = 1000

[[bodies]]
sphere_radius = 0.001
count = 5
lo = [0, 0, 0]
hi = [0.01, 0.01, 0.01]
material = "seed"
)";

std::filesystem::path write(const std::string& text) {
  const auto dir = test::scratch_dir();
  test::write_text(dir / "s.toml", text);
  return dir / "s.toml";
}

// A world of one seed-like material (G 10 MPa, nu 0.3, 1000 kg/m^3).
World seed_world() {
  World w;
  w.materials = {{{1e7, 0.3}, 1000}};
  set_interaction(w, 0, 0, {});
  return w;
}

// Two spheres of radius r at x = -/+ half, with the body's mass and principal moments.
BodyTemplate dimer(double half, double r, double mass, const Eigen::Vector3d& moments) {
  BodyTemplate t;
  t.spheres = {{{-half, 0, 0}, r}, {{half, 0, 0}, r}};
  t.mass = mass;
  t.inertia = moments;
  return t;
}

// No two spheres of different bodies overlap (all pairs, the definition).
void expect_no_overlap(const World& w) {
  for (std::size_t i = 0; i < w.spheres.size(); ++i)
    for (std::size_t j = i + 1; j < w.spheres.size(); ++j) {
      if (w.spheres[i].body == w.spheres[j].body) continue;
      const auto& a = w.bodies[w.spheres[i].body];
      const auto& b = w.bodies[w.spheres[j].body];
      const double d = (a.x + a.q * w.spheres[i].offset - b.x - b.q * w.spheres[j].offset).norm();
      ASSERT_GE(d, w.spheres[i].radius + w.spheres[j].radius) << "spheres " << i << " and " << j;
    }
}

}  // namespace

TEST(Insertion, NoOverlapAndRandomOrientationAndSizes) {
  World w = seed_world();
  const BodyTemplate t = dimer(0.5e-3, 0.6e-3, 1e-6, {1e-13, 2e-13, 2e-13});
  Insertion how;
  how.lo = {0, 0, 0};
  how.hi = {0.02, 0.02, 0.02};
  how.count = 150;
  how.size_sd = 0.1;
  const InsertionResult r = insert_bodies(w, t, how);
  EXPECT_EQ(r.inserted, 150);
  expect_no_overlap(w);
  // Mass scales as s^3 with the sampled size factor.
  for (std::size_t k = 0; k < r.scales.size(); ++k)
    EXPECT_NEAR(w.bodies[k].mass / (t.mass * std::pow(r.scales[k], 3)), 1, 1e-12);
  EXPECT_GT(std::abs(w.bodies[0].q.w()), 0.0);
  EXPECT_NE(w.bodies[0].q.coeffs(), w.bodies[1].q.coeffs());
}

// Placing is tested on a grid of cells now: a dense fill of small bodies around a large body
// already in the world (its sphere ten times theirs, beyond one cell) must still find every
// overlap, and stop when the region is full.
TEST(Insertion, ADenseFillAroundALargerBodyOverlapsNothingAndStopsWhenFull) {
  World w = seed_world();
  add_body(w, {{Eigen::Vector3d::Zero(), 3e-3}}, 1e-4, Eigen::Vector3d::Constant(1e-10), 0, {5e-3, 5e-3, 5e-3},
           Eigen::Quaterniond::Identity());
  const BodyTemplate t = dimer(0.2e-3, 0.3e-3, 1e-7, {1e-15, 2e-15, 2e-15});
  Insertion how;
  how.lo = {0, 0, 0};
  how.hi = {0.01, 0.01, 0.01};
  how.count = 100000;
  how.size_classes = {0.8, 1.0, 1.3};
  how.max_attempts_per_body = 200;
  const InsertionResult r = insert_bodies(w, t, how);
  EXPECT_GT(r.inserted, 100);
  EXPECT_LT(r.inserted, how.count);  // full
  expect_no_overlap(w);
}

TEST(Scenario, LoadsAndChoosesTheTimeStep) {
  const Scenario s = load_scenario(write(base));
  EXPECT_EQ(s.world.bodies.size(), 5u);
  // 0.2 of the Rayleigh step: pi r sqrt(rho/G)/(0.1631 nu + 0.8766).
  const double tr = 3.141592653589793 * 1e-3 * std::sqrt(1000 / 1e7) / (0.1631 * 0.3 + 0.8766);
  EXPECT_NEAR(s.world.dt / (0.2 * tr), 1, 1e-12);
}

TEST(Scenario, UnknownKeysAndBadValuesNameTheKey) {
  const std::pair<std::string, std::string> cases[] = {
      {base + "\n[output]\nevery = 0.001\nfrmaes = true\n", "output.frmaes: unknown key"},
      {base + "\n[[wall]]\ntype = \"cylinder\"\nmaterial = \"seed\"\n", "wall[0].type"},
      {base + "\n[[interaction]]\nmaterials = [\"seed\", \"glass\"]\n", "unknown material 'glass'"},
      {base + "\n[[interaction]]\nmaterials = [\"seed\", \"seed\"]\nrestitution = 1.5\n", "out of range"},
      {std::string("[simulation]\nduration = 0.1\n"), "at least one [[material]]"},
      {base + "[simulation2]\n", "unknown key"},
      {"[simulation\n", "not valid TOML"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.second);
    test::expect_error([&] { load_scenario(write(c.first)); }, c.second);
  }
}

TEST(Scenario, UnsafeTimeStepIsRefusedUnlessForced) {
  std::string text = base;
  text.replace(text.find("duration = 0.01"), 15, "duration = 0.01\ntime_step = 1e-3");
  test::expect_error([&] { load_scenario(write(text)); }, "beyond the safe 40 %");
  text.replace(text.find("time_step = 1e-3"), 16, "time_step = 1e-3\nforce_time_step = true");
  EXPECT_NO_THROW(load_scenario(write(text)));
}

TEST(Scenario, BlowUpStopsTheRunWithAClearError) {
  // Two spheres thrown together with a forced, far too large time step.
  std::string text = R"(
[simulation]
duration = 0.01
time_step = 2e-4
force_time_step = true
gravity = [0, 0, 0]
[[material]]
name = "seed"
shear_modulus = 1e7
density = 1000
[[bodies]]
sphere_radius = 0.001
count = 40
lo = [0, 0, 0]
hi = [0.006, 0.006, 0.006]
velocity = [0, 0, 0]
material = "seed"
[[wall]]
type = "box"
lo = [0, 0, 0]
hi = [0.006, 0.006, 0.006]
material = "seed"
)";
  Scenario s = load_scenario(write(text));
  for (auto& b : s.world.bodies) b.v = {3, -2, 1};
  const auto dir = test::scratch_dir() / "out";
  test::expect_error([&] { run_scenario(s, dir); }, "blow-up at t");
  EXPECT_TRUE(std::filesystem::exists(dir / "series.csv"));

  // With the overlap limit at its loosest, the energy check still catches the same instability.
  text.replace(text.find("force_time_step = true"), 22, "force_time_step = true\nmax_overlap = 0.5");
  Scenario loose = load_scenario(write(text));
  for (auto& b : loose.world.bodies) b.v = {3, -2, 1};
  test::expect_error([&] { run_scenario(loose, test::scratch_dir() / "out2"); }, "blow-up at t");
}

TEST(CliRun, ImpactExampleWritesFramesAndSeries) {
  const auto dir = test::scratch_dir();
  const auto r = test::run_clumpkit("run " + test::source_path("examples/impact.toml") + " -q -o " +
                                    test::shell_quote(dir / "out"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "frame.pvd"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "frame_00000.vtp"));
  std::ifstream in(dir / "out" / "series.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("time_s,kinetic_energy_J,contacts", 0), 0u) << header;
  int rows = 0;
  for (std::string l; std::getline(in, l);) ++rows;
  EXPECT_GT(rows, 20);
  const auto bad = test::run_clumpkit("run " + test::shell_quote(dir / "missing.toml"));
  EXPECT_EQ(bad.status, 1);
}

TEST(CliRun, EveryExampleRuns) {
  for (const char* name : {"impact", "pour", "clump_drop", "plate_lift"}) {
    SCOPED_TRACE(name);
    const auto dir = test::scratch_dir() / name;
    const auto r = test::run_clumpkit(std::string("run ") + test::source_path("examples/") + name + ".toml -q -o " +
                                      test::shell_quote(dir));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("final kinetic energy"), std::string::npos);
    EXPECT_TRUE(std::filesystem::exists(dir / "series.csv"));
  }
}

TEST(CliRun, ResumedRunWithRainContinuesBitForBit) {
  const std::string text = R"(
[simulation]
duration = 0.05
rolling_model = "cdt"
[[material]]
name = "seed"
shear_modulus = 1e7
density = 1000
[[interaction]]
materials = ["seed", "seed"]
restitution = 0.4
friction = 0.5
rolling_friction = 0.05
[[wall]]
type = "box"
lo = [0, 0, 0]
hi = [0.008, 0.008, 0.02]
open_top = true
material = "seed"
[[bodies]]
sphere_radius = 0.0008
count = 20
batches = 3
every = 0.015
size_sd = 0.1
lo = [0, 0, 0.005]
hi = [0.008, 0.008, 0.02]
material = "seed"
[output]
every = 0.01
)";
  const auto file = write(text);
  const auto dir = file.parent_path();
  const auto once = test::run_clumpkit("run " + test::shell_quote(file) + " -q -o " + test::shell_quote(dir / "once"));
  ASSERT_EQ(once.status, 0) << once.err;
  auto part = test::run_clumpkit("run " + test::shell_quote(file) + " -q --until 0.023 -o " + test::shell_quote(dir / "split"));
  ASSERT_EQ(part.status, 0) << part.err;
  part = test::run_clumpkit("run " + test::shell_quote(file) + " -q --resume -o " + test::shell_quote(dir / "split"));
  ASSERT_EQ(part.status, 0) << part.err;
  const auto slurp = [](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  // Rain: three batches of 20 (at 0, 0.015, 0.03 s), the last one after the split.
  World w;
  w.materials = {{{2.6e7, 0.3}, 1000}};
  RunCursor cursor;
  read_checkpoint(dir / "once" / "checkpoint.bin", w, cursor, load_scenario(file).identity);
  EXPECT_EQ(w.bodies.size(), 60u);
  EXPECT_TRUE(slurp(dir / "once" / "checkpoint.bin") == slurp(dir / "split" / "checkpoint.bin"))
      << "the resumed run's final state differs from the uninterrupted one";
  EXPECT_EQ(slurp(dir / "once" / "series.csv"), slurp(dir / "split" / "series.csv"));
  const auto bad = test::run_clumpkit("run " + test::shell_quote(file) + " -q --resume -o " + test::shell_quote(dir / "none"));
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("no checkpoint"), std::string::npos) << bad.err;
  // A kill between the series and checkpoint renames leaves a row past the checkpoint: the
  // resume drops it and the series ends as the uninterrupted one; a deleted series is refused.
  part = test::run_clumpkit("run " + test::shell_quote(file) + " -q --until 0.023 -o " + test::shell_quote(dir / "killed"));
  ASSERT_EQ(part.status, 0) << part.err;
  std::string rows = slurp(dir / "killed" / "series.csv");
  const std::string last = rows.substr(rows.rfind('\n', rows.size() - 2) + 1);
  test::write_text(dir / "killed" / "series.csv", rows + "0.0299" + last.substr(last.find(',')));
  part = test::run_clumpkit("run " + test::shell_quote(file) + " -q --resume -o " + test::shell_quote(dir / "killed"));
  ASSERT_EQ(part.status, 0) << part.err;
  EXPECT_EQ(slurp(dir / "once" / "series.csv"), slurp(dir / "killed" / "series.csv"));
  std::filesystem::remove(dir / "killed" / "series.csv");
  part = test::run_clumpkit("run " + test::shell_quote(file) + " -q --resume -o " + test::shell_quote(dir / "killed"));
  EXPECT_EQ(part.status, 1);
  EXPECT_NE(part.err.find("series.csv' is missing"), std::string::npos) << part.err;
  // A checkpoint with one bit flipped, or one another scenario wrote, is refused (issue 18: one
  // flip resumed silently, another ran past 30 s; a foreign checkpoint resumed).
  std::filesystem::create_directories(dir / "flipped");
  std::string bytes = slurp(dir / "split" / "checkpoint.bin");
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x10);
  test::write_text(dir / "flipped" / "checkpoint.bin", bytes);
  const auto flipped = test::run_clumpkit("run " + test::shell_quote(file) + " -q --resume -o " + test::shell_quote(dir / "flipped"));
  EXPECT_EQ(flipped.status, 1);
  EXPECT_NE(flipped.err.find("is damaged"), std::string::npos) << flipped.err;
  std::string other_text = text;
  other_text.replace(other_text.find("count = 20"), 10, "count = 21");
  const auto other = dir / "other.toml";
  test::write_text(other, other_text);
  const auto foreign = test::run_clumpkit("run " + test::shell_quote(other) + " -q --resume -o " + test::shell_quote(dir / "split"));
  EXPECT_EQ(foreign.status, 1);
  EXPECT_NE(foreign.err.find("belongs to another run"), std::string::npos) << foreign.err;
}

TEST(Counter, CountsEachBodyOnceByItsIdWhateverItsPlaceInTheList) {
  World w;
  w.materials = {{{1e7, 0.3}, 1000}};
  set_interaction(w, 0, 0, {});
  for (double z : {1.0, -1.0, 2.0}) add_sphere(w, 0.1, 1000, 0, {0, 0, z});  // ids 0, 1, 2; id 1 starts behind
  Counter plane;
  plane.name = "sensor";
  Counter box;
  box.name = "bin", box.box = true, box.lo = {-1, -1, -4}, box.hi = {1, 1, -2};
  const std::vector<Counter> counters{plane, box};
  CounterState s;
  update_counters(w, counters, s);
  EXPECT_TRUE(s.events.empty());
  w.time = 0.1, w.bodies[0].x.z() = -0.5;
  update_counters(w, counters, s);
  ASSERT_EQ(s.events.size(), 1u);
  EXPECT_EQ(s.events[0].body, 0u);
  EXPECT_DOUBLE_EQ(s.events[0].time, 0.1);
  w.time = 0.2, w.bodies[0].x.z() = 1;  // back in front, then behind again: still counted once
  update_counters(w, counters, s);
  w.time = 0.3, w.bodies[0].x.z() = -1, w.bodies[2].x.z() = -3;  // body 2 passes the plane and lands in the bin
  std::swap(w.bodies[0], w.bodies[2]);  // a sort reorders the list: ids travel with the bodies
  update_counters(w, counters, s);
  add_sphere(w, 0.1, 1000, 0, {0, 0, 1});  // rain: id 3, first seen in front
  update_counters(w, counters, s);
  w.time = 0.4, w.bodies[3].x.z() = -2.5;
  update_counters(w, counters, s);
  EXPECT_EQ(s.totals(), (std::vector<long>{3, 2}));  // plane: 0, 2, 3; bin: 2, 3; body 1 never (started behind)
  std::vector<std::uint64_t> plane_ids;
  for (const auto& e : s.events)
    if (e.counter == 0) plane_ids.push_back(e.body);
  EXPECT_EQ(plane_ids, (std::vector<std::uint64_t>{0, 2, 3}));
  EXPECT_EQ(count_events_csv(counters, s).substr(0, 29), "time_s,counter,body_id\n0.1,se");
}

TEST(CliRun, CountersLogTheBodiesCrossingThemAndResumeBitForBit) {
  const std::string text = R"(
[simulation]
duration = 0.1
[[material]]
name = "seed"
shear_modulus = 1e7
density = 1000
[[wall]]
type = "box"
lo = [0, 0, 0]
hi = [0.01, 0.01, 0.03]
open_top = true
material = "seed"
[[bodies]]
sphere_radius = 0.0008
count = 10
lo = [0, 0, 0]
hi = [0.01, 0.01, 0.0035]
material = "seed"
[[bodies]]
sphere_radius = 0.0008
count = 10
lo = [0, 0, 0.015]
hi = [0.01, 0.01, 0.028]
seed = 2
material = "seed"
[[counter]]
name = "sensor"
point = [0, 0, 0.01]
normal = [0, 0, 1]
[[counter]]
name = "floor-bin"
type = "box"
lo = [0, 0, 0]
hi = [0.01, 0.01, 0.004]
[output]
every = 0.01
frames = false
)";
  const auto file = write(text);
  const auto dir = file.parent_path();
  const auto once = test::run_clumpkit("run " + test::shell_quote(file) + " -q -o " + test::shell_quote(dir / "once"));
  ASSERT_EQ(once.status, 0) << once.err;
  const std::string counts = test::read_text(dir / "once" / "counts.csv");
  std::istringstream in(counts);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "time_s,counter,body_id");
  std::set<long> sensor, bin;
  while (std::getline(in, line)) {
    const auto a = line.find(','), b = line.rfind(',');
    const std::string name = line.substr(a + 1, b - a - 1);
    const long id = std::stol(line.substr(b + 1));
    EXPECT_GE(id, 10) << "a body of the lower group (ids 0-9, inside both counters from the start) was counted: " << line;
    (name == "sensor" ? sensor : bin).insert(id);
  }
  EXPECT_EQ(sensor.size(), 10u) << counts;  // every upper body falls past z = 10 mm, each once
  EXPECT_LE(bin.size(), 10u);
  const std::string series = test::read_text(dir / "once" / "series.csv");
  EXPECT_NE(series.find(",count_sensor,count_floor-bin\n"), std::string::npos);
  const std::string last = series.substr(series.rfind('\n', series.size() - 2) + 1);
  EXPECT_NE(last.find(fmt::format(",10,{}\n", bin.size())), std::string::npos) << last;
  auto part = test::run_clumpkit("run " + test::shell_quote(file) + " -q --until 0.035 -o " + test::shell_quote(dir / "split"));
  ASSERT_EQ(part.status, 0) << part.err;
  part = test::run_clumpkit("run " + test::shell_quote(file) + " -q --resume -o " + test::shell_quote(dir / "split"));
  ASSERT_EQ(part.status, 0) << part.err;
  EXPECT_EQ(test::read_text(dir / "split" / "counts.csv"), counts);
  EXPECT_EQ(test::read_text(dir / "split" / "series.csv"), series);
  for (const auto& [key, says] : std::vector<std::pair<std::string, std::string>>{
           {"[[counter]]\nname = \"a b\"\npoint = [0, 0, 0]\n", "letters, digits"},
           {"[[counter]]\ntype = \"disk\"\npoint = [0, 0, 0]\n", "not one of plane, box"},
           {"[[counter]]\npoint = [0, 0, 0]\nnormal = [0, 0, 0]\n", "must not be zero"},
           {"[[counter]]\ntype = \"box\"\nlo = [0, 0, 0]\nhi = [1, 0, 1]\n", "must exceed lo"},
           {"[[counter]]\nname = \"x\"\npoint = [0, 0, 0]\n[[counter]]\nname = \"x\"\npoint = [0, 0, 1]\n", "used twice"},
           {"[[counter]]\npoint = [0, 0, 0]\nlo = [0, 0, 0]\n", "lo"}}) {
    const auto bad = write(base + key);
    try {
      load_scenario(bad);
      ADD_FAILURE() << key << " was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  }
}
