#pragma once
// Shared pieces of the `clumpkit` subcommands.
#include "clumpkit/shape/mesh.hpp"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace clumpkit::cli {

// Exit status a subcommand asks for (0 unless it sets one): 1 bad input or failed check.
struct Status {
  int code = 0;
};

void add_mesh_command(CLI::App& app, Status& status);
void add_fit_command(CLI::App& app, Status& status);
void add_info_command(CLI::App& app, Status& status);
void add_export_command(CLI::App& app, Status& status);
void add_import_command(CLI::App& app, Status& status);
void add_run_command(CLI::App& app, Status& status);
void add_pile_command(CLI::App& app, Status& status);
void add_study_command(CLI::App& app, Status& status);
void add_repose_command(CLI::App& app, Status& status);
void add_calibrate_command(CLI::App& app, Status& status);
void add_compare_command(CLI::App& app, Status& status);
void add_meter_command(CLI::App& app, Status& status);

// Adds `--units mm|cm|m|in` (default mm) bound to `units`.
CLI::Option* add_units_option(CLI::App& cmd, std::string& units);

// A mass: "2.7mg", "0.0027g", "2.7e-6kg" or a bare number of kg. Throws clumpkit::Error naming the fix.
double parse_mass(const std::string& text);

// Sphere counts written "9,15,28" (each 1 to 1000, none twice); errors name `option` (and, for a
// word that is no count, say what else it may be: `alternatives`, e.g. " or 'auto'").
std::vector<int> parse_sphere_counts(const std::string& text, const std::string& option, const std::string& alternatives = "");

// Warnings go to stderr as "warning: ...".
void warn(const std::string& message);

// A mesh file loaded in `units`, its loader's warnings (an implausible size for the unit, primitives
// ignored) printed as warnings naming the file.
shape::Mesh load_mesh_warned(const std::string& path, const std::string& units);

}  // namespace clumpkit::cli
