// clumpkit: particle-shape modelling for DEM. Each subcommand lives in its own cmd_*.cpp.
#include "cli.hpp"
#include "clumpkit/atomic_file.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/progress.hpp"
#include "clumpkit/shape/mesh_io.hpp"
#include "clumpkit/value_text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>

namespace clumpkit::cli {

CLI::Option* add_units_option(CLI::App& cmd, std::string& units) {
  return cmd.add_option("--units", units, "length unit of the mesh file's coordinates")
      ->check(CLI::IsMember({"mm", "cm", "m", "in"}))
      ->default_val("mm");
}

void warn(const std::string& message) { std::cerr << "warning: " << message << "\n"; }

std::vector<int> parse_sphere_counts(const std::string& text, const std::string& option, const std::string& alternatives) {
  std::vector<int> counts;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    std::size_t used = 0;
    int n = 0;
    try {
      n = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size())
      throw Error(fmt::format("{} '{}': '{}' is not a sphere count; give a whole number or a list such as 9,15,28{}", option, text, item,
                              alternatives));
    if (n < 1 || n > 1000) throw Error(fmt::format("{} {} is out of range; use 1 to 1000 spheres", option, n));
    if (std::find(counts.begin(), counts.end(), n) != counts.end()) throw Error(fmt::format("{} '{}' names {} twice", option, text, n));
    counts.push_back(n);
  }
  if (counts.empty()) throw Error(fmt::format("{} is empty; give a sphere count or a list such as 9,15,28", option));
  return counts;
}

shape::Mesh load_mesh_warned(const std::string& path, const std::string& units) {
  shape::LoadReport report;
  shape::Mesh mesh = shape::load_mesh(path, shape::parse_length_unit(units), &report);
  for (const auto& w : report.warnings) warn(path + ": " + w);
  return mesh;
}

CLI::Validator bounded(const Bound& bound) {
  const std::string unit = *bound.unit ? std::string(" ") + bound.unit : "";
  return CLI::Validator(
      [bound](std::string& text) -> std::string {
        const NumberText n = read_number(text);
        if (!n.why.empty()) return n.why;
        try {
          checked(n.value, bound, "the value");  // the bound's own refusal, as every other door words it
        } catch (const Error& e) {
          return e.what();
        }
        return "";
      },
      fmt::format("{:g} to {:g}{}", bound.lo, bound.hi, unit));
}

void require_finite_numbers(CLI::App& app) {
  static const CLI::Validator finite(
      [](std::string& text) -> std::string {
        const NumberText n = read_number(text);
        if (!n.why.empty()) return n.why;
        return std::isfinite(n.value) ? "" : fmt::format("'{}' is not a finite number", text);
      },
      "");
  for (CLI::Option* o : app.get_options())
    if (o->get_type_name().rfind("FLOAT", 0) == 0) o->check(finite);
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) require_finite_numbers(*sub);
}

namespace {

// Long work shows itself on stderr: a task that has run for 2 s prints how far it is and the
// time it still needs, then every 10 s, then that it finished.
void print_progress(std::string_view task, double fraction) {
  using clock = std::chrono::steady_clock;
  static std::string current;
  static clock::time_point start, last;
  static bool shown = false;
  const auto now = clock::now();
  if (task != current) {
    current = task;
    start = now;
    shown = false;
  }
  const double elapsed = std::chrono::duration<double>(now - start).count();
  if (fraction >= 1) {
    if (shown) std::cerr << current << ": done in " << static_cast<long>(elapsed + 0.5) << " s\n";
    current.clear();
    return;
  }
  if (elapsed < 2 || (shown && now - last < std::chrono::seconds(10)) || fraction <= 0) return;
  std::cerr << current << ": " << static_cast<int>(100 * fraction) << " %, about "
            << static_cast<long>(elapsed * (1 - fraction) / fraction + 0.5) << " s to go\n";
  shown = true;
  last = now;
}

}  // namespace

}  // namespace clumpkit::cli

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // each line reaches a log as it is printed (nohup, batch jobs), not at the end
  CLI::App app{"clumpkit: multi-sphere clumps for DEM, from a seed mesh to the DEM codes"};
  app.set_version_flag("--version", std::string("clumpkit ") + CLUMPKIT_VERSION);
  app.require_subcommand(1);
  const clumpkit::ProgressScope progress(clumpkit::cli::print_progress);  // this command's progress lines on stderr
  clumpkit::cli::Status status;
  clumpkit::cli::add_mesh_command(app, status);
  clumpkit::cli::add_fit_command(app, status);
  clumpkit::cli::add_info_command(app, status);
  clumpkit::cli::add_export_command(app, status);
  clumpkit::cli::add_import_command(app, status);
  clumpkit::cli::add_run_command(app, status);
  clumpkit::cli::add_pile_command(app, status);
  clumpkit::cli::add_study_command(app, status);
  clumpkit::cli::add_calibrate_command(app, status);
  clumpkit::cli::add_repose_command(app, status);
  clumpkit::cli::add_compare_command(app, status);
  clumpkit::cli::add_meter_command(app, status);
  clumpkit::cli::require_finite_numbers(app);
  try {
    const clumpkit::InputScope inputs;  // the files this command reads, never its outputs
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "error: " << e.what() << "\n(run with --help for usage)\n";
    return 2;
  } catch (const clumpkit::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the file system refused (not a directory, permission denied, a loop of links):
    // the user's to fix, named with the path.
    std::cerr << "error: " << e.code().message() << ": '" << e.path1().string() << "'"
              << (e.path2().empty() ? "" : " -> '" + e.path2().string() + "'")
              << "; check the path and its permissions\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory; use a smaller mesh or fewer samples\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: internal: " << e.what() << " (please report this)\n";
    return 3;
  }
  return status.code;
}
