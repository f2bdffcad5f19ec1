#pragma once
// Shared pieces of the `clumpkit` subcommands.
#include "clumpkit/bounds.hpp"
#include "clumpkit/shape/mesh.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>

#include <string>
#include <vector>

namespace clumpkit::cli {

// The ranges of the whole-number options, in one place: every --threads, --jobs, --np,
// --repeats and sphere count is checked against its range by CLI11 (a usage error, exit 2).
inline const CLI::Range thread_range(static_cast<int>(thread_count_bound.lo), static_cast<int>(thread_count_bound.hi));
inline const CLI::Range job_range(1, 256);             // runs at once
inline const CLI::Range process_range(1, 4096);        // MPI processes
inline const CLI::Range repeat_range(1, 100000);       // repeats, piles, oscillations
inline const CLI::Range sphere_count_range(1, 1000);   // spheres in a clump (shape::max_clump_spheres)
// Seeds: whole numbers >= 0 (a -1 was stored as 18446744073709551615); times: finite, >= 0.
inline const CLI::Validator seed_number(
    [](std::string& text) -> std::string {
      const bool whole = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos && text.size() <= 19;
      return whole ? std::string() : "a seed is a whole number >= 0 (got " + text + ")";
    },
    "SEED >= 0");
inline const CLI::Validator non_negative_seconds(
    [](std::string& text) -> std::string {
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      const bool ok = end && *end == '\0' && !text.empty() && std::isfinite(v) && v >= 0;
      return ok ? std::string() : "a time in seconds is a finite number >= 0 (got " + text + ")";
    },
    "SECONDS >= 0");

// A number of a physical kind on the command line, within its bound (clumpkit/bounds.hpp): a
// usage error (exit 2) naming the option, the kind and the range.
CLI::Validator bounded(const Bound& bound);
// Every FLOAT option of `app` and its subcommands refuses what is not a finite number (nan, inf,
// 1e400) before any work; the walk is over CLI11's own option lists, so no option is missed.
void require_finite_numbers(CLI::App& app);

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
