// The real binary: a tiny sphere-count study end to end (one count, two piles at once, the
// quick preset shrunk further), its report with confidence intervals, and `clumpkit repose`
// reading a pile's last frame to the same angles as the pile's own result.
#include "support/run_command.hpp"
#include "support/test_meshes.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

using namespace clumpkit;
using test::read_json;
using test::read_text;
using test::run_clumpkit;

namespace {
const auto q = test::shell_quote;
}  // namespace

TEST(CliStudy, TinyStudyReportsIntervalsAndReposeReadsItsFrameAlike) {
  const auto dir = test::scratch_dir();
  const std::string mesh = test::source_path("meshes/sesame.stl");
  auto r = run_clumpkit("study " + mesh + " --counts 9 --repeats 2 --jobs 2 --preset quick --scale 0.15 --frames "
                        "--measured-internal 41.1:1.5:5 --measured-external 46.8 -o " + q(dir / "s"));
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("pile 2/2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Quick preset: its piles are too small to decide N"), std::string::npos) << r.out;
  const auto j = read_json(dir / "s" / "study.json");
  ASSERT_EQ(j["rows"].size(), 1u);
  const auto& row = j["rows"][0];
  EXPECT_EQ(row["spheres"], 9);
  EXPECT_EQ(row["external"]["of"], 2);
  EXPECT_EQ(row["piles"].size(), 2u);
  EXPECT_EQ(j["measured"]["internal"]["n"], 5);
  if (row["external"]["n"] == 2) {
    EXPECT_TRUE(row["external"]["ci95"].is_number());
  }
  const std::string md = read_text(dir / "s" / "study.md");
  EXPECT_NE(md.find("95 % confidence interval"), std::string::npos);
  EXPECT_NE(md.find("N09/pile1/profile.svg"), std::string::npos);
  EXPECT_NE(read_text(dir / "s" / "N09" / "pile1" / "profile.svg").find("<circle"), std::string::npos);  // the seeds drawn

  // The last frame of pile 1, read by `clumpkit repose` with the pile's clump: the same angles.
  const auto pile = dir / "s" / "N09" / "pile1";
  const auto result = read_json(pile / "result.json");
  std::filesystem::path last;
  for (const auto& e : std::filesystem::directory_iterator(pile / "frames"))
    if (e.path().extension() == ".vtp" && e.path().filename().string().find("walls") == std::string::npos &&
        (last.empty() || e.path().filename() > last.filename()))
      last = e.path();
  ASSERT_FALSE(last.empty());
  r = run_clumpkit("repose " + q(last) + " --scale 0.15 --clump " + q(dir / "s" / "N09" / "clump.json") + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto again = nlohmann::json::parse(r.out);
  for (const char* side : {"internal", "external"})
    for (const char* lr : {"left", "right"}) {
      const auto& a = result[side][lr]["angle_deg"];
      const auto& b = again[side][lr]["angle_deg"];
      ASSERT_EQ(a.is_null(), b.is_null()) << side << " " << lr;
      if (!a.is_null()) {
        EXPECT_NEAR(a.get<double>(), b.get<double>(), 0.01) << side << " " << lr;
      }
    }
  // Bad input is refused with the reason.
  test::write_text(dir / "junk.dump", "ITEM: ATOMS id x y z\n1 0 0 0\n");
  r = run_clumpkit("repose " + q(dir / "junk.dump"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("no 'radius' column"), std::string::npos) << r.err;
  r = run_clumpkit("study " + mesh + " --counts 9 --measured-internal nan --measured-external 46.8 -o " + q(dir / "bad"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("not a finite number"), std::string::npos) << r.err;
  for (const char* scale : {"0", "-1", "nan", "inf"}) {
    r = run_clumpkit("pile " + test::source_path("examples/sesame9.json") + " --scale " + scale + " -o " + q(dir / "z"));
    EXPECT_EQ(r.status, 2) << scale;  // a usage error: the option's own bound
    EXPECT_NE(r.err.find("--scale"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "z" / "result.json"));
  }
}

// `clumpkit calibrate` refuses what cannot be calibrated before any pile runs, and says why.
TEST(CliCalibrate, RefusesBadInputBeforeAnyPile) {
  const auto dir = test::scratch_dir();
  const auto q = [](const std::filesystem::path& p) { return test::shell_quote(p); };
  const std::string clump = test::source_path("examples/sesame9.json"), out = " -o " + q(dir / "cal");
  const std::string measured = " --measured-internal 41.1 --measured-external 46.8";
  for (const auto& [args, says] : std::vector<std::pair<std::string, std::string>>{
           {" --measured-internal 41.1 --measured-external 146.8", "--measured-external 146.8 is out of range"},
           {measured + " --factor seed_seed.fricton=0.3:0.5", "seed_seed.fricton: unknown key"},
           {measured + " --factor seed_seed.friction=0.5:0.3", "low end must be below"},
           {measured + " --factor seed_seed.friction=0.3:50", "out of range"},
           {measured + " --factor seed_seed.friction=0.3:0.6 --factor seed_seed.friction=0.4:0.5", "given twice"},
           {measured + " --design bbd", "use --design ccd"},
           {measured + " --design lhs:3 --centre-points 0", "fewer than the 6 coefficients"},
           {measured + " --measured-bulk -5", "--measured-bulk -5 is out of range"},
           {measured + " --confirm 1", "--confirm must be 2 to 100"}}) {
    const auto r = run_clumpkit("calibrate " + clump + args + out);
    EXPECT_EQ(r.status, 1) << args;
    EXPECT_NE(r.err.find(says), std::string::npos) << args << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "cal")) << args;
  }
}

// A real calibration, as small as a pile can be: one factor, its two ends and two centre piles,
// two confirmations, the tiny box. Its numbers mean nothing at this size; the path is the
// point: real piles in design/ and confirm/, the report, a config that reads back, and a second
// run that reuses every pile.
TEST(CliCalibrate, TinyRealCalibrationWritesItsReportAndReusesItsPiles) {
  const auto dir = test::scratch_dir();
  const std::string cmd = "calibrate " + test::source_path("examples/sesame9.json") +
                          " --measured-internal 35 --measured-external 30 --factor seed_seed.rolling_friction=0.02:0.08 "
                          "--centre-points 2 --confirm 2 --jobs 2 --preset quick -o " +
                          test::shell_quote(dir / "cal");
  auto r = run_clumpkit(cmd);
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("face-centred central composite over 1 factor: 4 runs (2 at the centre)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("confirmation pile 2/2"), std::string::npos) << r.out;
  for (const char* f : {"calibration.md", "calibration.json", "calibrated.toml", "design/run04/result.json", "confirm/pile2/result.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / "cal" / f)) << f;
  const auto j = read_json(dir / "cal" / "calibration.json");
  ASSERT_EQ(j["runs"].size(), 4u);
  const double mr = j["optimum"]["seed_seed.rolling_friction"].get<double>();
  EXPECT_GE(mr, 0.02);
  EXPECT_LE(mr, 0.08);
  EXPECT_EQ(j["responses"].size(), 2u);
  EXPECT_NE(read_text(dir / "cal" / "calibrated.toml").find("rolling_friction = "), std::string::npos);
  r = run_clumpkit(cmd);
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  std::size_t reused = 0;
  for (std::size_t at = 0; (at = r.out.find("(finished before: reused)", at)) != std::string::npos; ++at) ++reused;
  EXPECT_EQ(reused, 6u) << r.out;
}

// `--collect DIR`: the design's piles written as LIGGGHTS decks for another machine, none run
// here, a script to run them, no report yet; the same again writes nothing new (the decks are
// still pending); `--engine native` with it is refused.
TEST(CliCalibrate, CollectWritesTheDesignsDecksAndRunsNone) {
  const auto dir = test::scratch_dir();
  const std::string base = "calibrate " + test::source_path("examples/sesame9.json") +
                           " --measured-internal 35 --measured-external 30 --factor seed_seed.rolling_friction=0.02:0.08 "
                           "--centre-points 2 --confirm 2 --preset quick --scale 0.15";
  const std::string cmd = base + " --collect " + test::shell_quote(dir / "cal");
  auto r = run_clumpkit(cmd);
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("4 LIGGGHTS decks are written and not yet run (the design)"), std::string::npos) << r.out;
  for (int k = 1; k <= 4; ++k) {
    const auto run = dir / "cal" / "design" / fmt::format("run{:02d}", k);
    EXPECT_TRUE(std::filesystem::exists(run / "liggghts" / "in.piling")) << run;
    EXPECT_FALSE(std::filesystem::exists(run / "result.json")) << run;
  }
  const std::string script = read_text(dir / "cal" / "run-decks.sh");
  EXPECT_NE(script.find("design/run04/liggghts"), std::string::npos) << script;
  EXPECT_FALSE(std::filesystem::exists(dir / "cal" / "calibration.md"));
  EXPECT_FALSE(std::filesystem::exists(dir / "cal" / "confirm"));
  r = run_clumpkit(cmd);
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("4 LIGGGHTS decks are written and not yet run"), std::string::npos) << r.out;
  r = run_clumpkit(base + " --engine native --collect " + test::shell_quote(dir / "cal2"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("leave out --engine native"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "cal2"));
}

// `study --collect DIR`: every count's piles written as LIGGGHTS decks for another machine (a
// study in a box too large for this one), none run here, a script to run them, no statistics
// yet; the same again leaves them pending; with --calibrate the calibration's design waits first.
// --until-decided on real (tiny) piles: after the first two piles a count, one pile at a time
// (--jobs side by side) where the decision is least settled, each said and listed in the report, no count past
// --max-piles; run again, it reuses every pile and comes to the same place (its journal).
TEST(CliStudy, UntilDecidedAddsPilesWhereLeastSettledAndSaysWhatEachIsFor) {
  const auto dir = test::scratch_dir();
  const std::string cmd = "study " + test::source_path("meshes/sesame.stl") +
                          " --counts 3,4 --repeats 2 --until-decided --max-piles 3 --jobs 2 --preset quick --scale 0.15 "
                          "--measured-internal 41.1 --measured-external 46.8 -o " + q(dir / "s");
  auto r = run_clumpkit(cmd);
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("until decided: N = "), std::string::npos) << r.out;
  const auto j = read_json(dir / "s" / "study.json");
  ASSERT_EQ(j["rows"].size(), 2u);
  int total = 0;
  for (const auto& row : j["rows"]) {
    EXPECT_GE(row["piles"].size(), 2u);
    EXPECT_LE(row["piles"].size(), 3u);
    total += static_cast<int>(row["piles"].size());
  }
  const auto& sequence = j["sequence"];
  ASSERT_FALSE(sequence.empty());
  EXPECT_EQ(static_cast<int>(sequence.size()), total - 4 + 1) << sequence.dump();  // one line a pile added, and how it ended
  const std::string last = sequence.back().get<std::string>();
  EXPECT_TRUE(last.find("decided") != std::string::npos || last.find("--max-piles") != std::string::npos) << last;
  EXPECT_NE(read_text(dir / "s" / "study.md").find("## The piles added until decided"), std::string::npos);
  r = run_clumpkit(cmd);
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("(finished before: reused)"), std::string::npos) << r.out;
  EXPECT_EQ(read_json(dir / "s" / "study.json")["sequence"], sequence);
  EXPECT_NE(r.out.find("(journalled)"), std::string::npos) << r.out;  // the same piles taken from the journal
  // The journal: one entry a pile added, with the sequence's line.
  const auto journal = read_json(dir / "s" / "until-decided.json");
  ASSERT_EQ(journal["piles"].size() + 1, sequence.size()) << journal.dump();
  for (std::size_t k = 0; k < journal["piles"].size(); ++k) EXPECT_EQ(journal["piles"][k]["for"], sequence[k]);
  // Another study in the same folder (another tolerance) does not take the journal's piles as its choices.
  r = run_clumpkit(cmd + " --tolerance 3");
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("is another study's"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("(journalled)"), std::string::npos) << r.out;
  // Its options belong to it.
  r = run_clumpkit("study " + test::source_path("meshes/sesame.stl") + " --counts 3 --budget 1 --measured-internal 41.1 "
                   "--measured-external 46.8 -o " + q(dir / "t"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("belong to --until-decided"), std::string::npos) << r.err;
}

TEST(CliStudy, CollectWritesEveryCountsDecksAndRunsNone) {
  const auto dir = test::scratch_dir();
  const std::string base = "study " + test::source_path("meshes/sesame.stl") +
                           " --counts 3,4 --repeats 2 --measured-internal 35 --measured-external 30 --preset quick --scale 0.15";
  const std::string cmd = base + " --collect " + q(dir / "s");
  auto r = run_clumpkit(cmd);
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("engine liggghts, handed off (--collect)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("4 LIGGGHTS decks are written and not yet run (the study's piles)"), std::string::npos) << r.out;
  for (const char* n : {"N03", "N04"})
    for (const char* pile : {"pile1", "pile2"}) {
      const auto d = dir / "s" / n / pile;
      EXPECT_TRUE(std::filesystem::exists(d / "liggghts" / "in.piling")) << d;
      EXPECT_FALSE(std::filesystem::exists(d / "result.json")) << d;
    }
  EXPECT_NE(read_text(dir / "s" / "run-decks.sh").find("N04/pile2/liggghts"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "s" / "study.md"));
  r = run_clumpkit(cmd);
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("4 LIGGGHTS decks are written and not yet run"), std::string::npos) << r.out;
  r = run_clumpkit(base + " --calibrate --factor seed_seed.rolling_friction=0.02:0.08 --centre-points 2 --confirm 2 --collect " +
                   q(dir / "c"));
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("4 LIGGGHTS decks are written and not yet run (the calibration's design)"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "c" / "calibration" / "run-decks.sh"));
  EXPECT_FALSE(std::filesystem::exists(dir / "c" / "N03"));
  r = run_clumpkit(base + " --engine native --collect " + q(dir / "s2"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("leave out --engine native"), std::string::npos) << r.err;
}
