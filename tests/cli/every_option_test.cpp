// Every numeric option of every subcommand, as CLI11 lists it in the subcommand's help, fed NaN,
// -1, 0 and 1e300 on a command whose input does not exist: each ends at once with `error:` (exit
// 1 or 2), never exit 0, a crash, an internal error or a hang; and NaN, never a number of any
// kind, is refused by the option itself (its name in the error), before any input is read.
#include "support/run_command.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using clumpkit::test::run_clumpkit;

namespace {

// The section `title` of a CLI11 help text: its entries' first and second words (names, type).
std::vector<std::pair<std::string, std::string>> help_entries(const std::string& help, const std::string& title) {
  std::vector<std::pair<std::string, std::string>> out;
  std::stringstream in(help);
  bool inside = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(title, 0) == 0) {
      inside = true;
      continue;
    }
    if (inside && !line.empty() && line[0] != ' ') inside = false;  // the next section
    if (!inside || line.size() < 3 || line[2] == ' ') continue;  // a wrapped description
    std::stringstream words(line);
    std::string names, type;
    words >> names >> type;
    out.emplace_back(names, type);
  }
  return out;
}

// The long name of an option entry ("-n,--spheres" -> "--spheres").
std::string long_name(const std::string& names) {
  const auto at = names.rfind("--");
  return at == std::string::npos ? names : names.substr(at);
}

bool numeric(const std::string& type) {
  for (const char* t : {"INT", "UINT", "FLOAT", "NUMBER"})
    if (type.rfind(t, 0) == 0) return true;
  return false;
}

}  // namespace

TEST(EveryOption, EachNumericOptionRefusesNanAndNoValueCrashesHangsOrPassesSilently) {
  const auto dir = clumpkit::test::scratch_dir();
  const std::string missing = clumpkit::test::shell_quote(dir / "missing");
  const std::string out = clumpkit::test::shell_quote(dir / "out");
  clumpkit::test::write_text(dir / "a-file", "x");
  // Each subcommand with its required arguments, its input missing (or, for `mesh seed`, its
  // output under a regular file), so that no value starts real work.
  const std::map<std::string, std::string> bases = {
      {"mesh info", "mesh info " + missing + ".stl"},
      {"mesh check", "mesh check " + missing + ".stl"},
      {"mesh repair", "mesh repair " + missing + ".stl -o " + out + ".stl"},
      {"mesh split", "mesh split " + missing + ".stl -o " + out + ".stl"},
      {"mesh seed", "mesh seed sesame -o " + clumpkit::test::shell_quote(dir / "a-file" / "seed.stl")},
      {"fit", "fit " + missing + ".stl -n 3 -o " + out + ".json"},
      {"info", "info " + missing + ".json"},
      {"export", "export " + missing + ".json --to csv -o " + out},
      {"import", "import " + missing + ".csv --from csv -o " + out + ".json"},
      {"run", "run " + missing + ".toml -o " + out},
      {"pile", "pile " + missing + ".json -o " + out},
      {"study", "study " + missing + ".stl --measured-internal 41.1 --measured-external 46.8 -o " + out},
      {"calibrate", "calibrate " + missing + ".json --measured-internal 41.1 --measured-external 46.8 -o " + out},
      {"repose", "repose " + missing + ".dump"},
      {"compare", "compare " + missing + ".csv 1:1:5"},
      {"meter", "meter " + missing + ".json -o " + out},
  };
  std::vector<std::string> commands;
  for (const auto& [sub, type] : help_entries(run_clumpkit("--help").out, "Subcommands:")) {
    const auto nested = help_entries(run_clumpkit(sub + " --help").out, "Subcommands:");
    if (nested.empty()) commands.push_back(sub);
    for (const auto& [name, t] : nested) commands.push_back(sub + " " + name);
  }
  ASSERT_GE(commands.size(), 16u);
  int options = 0;
  for (const std::string& command : commands) {
    ASSERT_TRUE(bases.count(command)) << "give `" << command << "` a base invocation in this test";
    for (const auto& [names, type] : help_entries(run_clumpkit(command + " --help").out, "Options:")) {
      if (!numeric(type)) continue;
      ++options;
      const std::string option = long_name(names);
      for (const std::string value : {"nan", "-1", "0", "1e300"}) {
        const std::string args = bases.at(command) + " " + option + " " + value;
        SCOPED_TRACE(args);
        const auto t0 = std::chrono::steady_clock::now();
        const auto r = run_clumpkit(args);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        EXPECT_TRUE(r.status == 1 || r.status == 2) << r.status << "\n" << r.out << r.err;
        EXPECT_EQ(r.err.rfind("error:", 0), 0u) << r.err;
        EXPECT_EQ(r.err.find("internal"), std::string::npos) << r.err;
        EXPECT_LT(seconds, 10.0);  // a bound on a hang, not a speed claim: each ends at its first check
        if (value == "nan") {
          EXPECT_NE(r.err.find(option), std::string::npos) << "NaN reached the command: " << r.err;
        }
      }
    }
  }
  std::printf("%d numeric options of %zu commands, each given nan, -1, 0 and 1e300\n", options, commands.size());
  EXPECT_GE(options, 60);  // the help listing is still read: the subcommands have more than 60 numeric options
}
