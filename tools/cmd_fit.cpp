// clumpkit fit MESH -n N|N1,N2,...|auto -o CLUMP.json
#include "cli.hpp"
#include "progress_line.hpp"
#include "clumpkit/bounds.hpp"
#include "clumpkit/atomic_file.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump_document.hpp"
#include "clumpkit/shape/fit_auto.hpp"
#include "clumpkit/shape/fit_clump.hpp"
#include "clumpkit/shape/fit_ladder.hpp"
#include "clumpkit/shape/mesh_health.hpp"
#include "clumpkit/shape/mesh_io.hpp"
#include "clumpkit/shape/mesh_properties.hpp"
#include "clumpkit/shape/preview_svg.hpp"
#include "report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <unistd.h>

namespace clumpkit::cli {
namespace {

using namespace clumpkit::shape;

// The defaults are the library's: FitOptions{} and TimeStepMaterial{}.
const FitOptions fit_defaults{};
const TimeStepMaterial material_defaults{};

struct FitArgs {
  std::string mesh, count = "", output, units = "mm", containment = "inside", mass;
  std::optional<double> min_radius, radius, tolerance, density;  // not given: the documented defaults
  double waviness = fit_defaults.waviness_weight, inertia = fit_defaults.inertia_weight;
  std::optional<double> target;  // -n auto: default_target_precision
  std::optional<int> max_spheres;
  double shear_modulus = material_defaults.shear_modulus, poisson = material_defaults.poisson_ratio;
  std::uint64_t seed = fit_defaults.seed;
  int volume_samples = fit_defaults.volume_samples, surface_samples = fit_defaults.surface_samples;
  int threads = fit_defaults.threads;
  bool no_preview = false, quiet = false, allow_components = false, no_overlap = false;
};

// Every number of the command checked before any work, with the bound of its kind.
void check_fit_numbers(const FitArgs& a) {
  if (a.density) checked(*a.density, density_bound, "--density");
  checked(a.shear_modulus, shear_modulus_bound, "--shear-modulus");
  checked(a.poisson, poisson_ratio_bound, "--poisson");
  checked(a.waviness, objective_weight_bound, "--waviness-weight");
  checked(a.inertia, objective_weight_bound, "--inertia-weight");
  if (a.min_radius && !(std::isfinite(*a.min_radius) && *a.min_radius > 0))
    throw Error(fmt::format("--min-radius must be a positive length in mesh units (got {}); leave it out for the "
                            "default (T/4, lowered for N when N spheres of T/4 do not fit)", *a.min_radius));
  if (a.radius && !(std::isfinite(*a.radius) && *a.radius > 0))
    throw Error(fmt::format("--radius must be a positive length in mesh units (got {}); leave it out for spheres of "
                            "many sizes", *a.radius));
  if (a.radius && a.min_radius)
    throw Error("--radius gives every sphere one radius and --min-radius a smallest one: give one of them");
  if (a.tolerance && !(std::isfinite(*a.tolerance) && *a.tolerance >= 0))
    throw Error(fmt::format("--tolerance must be a length >= 0 in mesh units (got {}); leave it out for the default "
                            "1% of r_eq", *a.tolerance));
}

// STEM-SUFFIX beside `out` (s.json -> s-ladder.csv).
std::filesystem::path beside(const std::filesystem::path& out, const std::string& suffix) {
  return out.parent_path() / (out.stem().string() + suffix);
}

struct FitContext {
  const FitArgs& a;
  const Mesh& mesh;
  const FitOptions& options;
  MassSpec mass;
  TimeStepMaterial material;
  double metres = 1;  // per mesh unit
};

// The clump document of one fit, with the notes and the record `clumpkit fit` writes.
ClumpDocument fitted_document(const FitContext& f, const FitResult& result, const std::string& n_text, const AutoFit* search) {
  ClumpDocument doc = fitted_clump_document(f.mesh, result, f.options, f.mass, f.material, parse_length_unit(f.a.units), n_text);
  doc.source_mesh.path = f.a.mesh;
  doc.source_mesh.hash_fnv1a64 = file_hash(f.a.mesh);
  if (search) doc.fit->target_precision = search->target, doc.fit->target_reached = search->reached;
  return doc;
}

// Writes the clump file and (unless --no-preview) its preview; returns the preview's path or "".
std::string write_fitted(const FitContext& f, const ClumpDocument& doc, const std::filesystem::path& out) {
  write_clump_file(out, doc);
  if (f.a.no_preview) return "";
  const auto preview = std::filesystem::path(out).replace_extension(".svg");
  write_file_atomically(preview, clump_preview_svg(doc.clump, &f.mesh,
                                                   fmt::format("{}: {} spheres, precision {:.3f}", f.a.mesh, doc.clump.spheres.size(),
                                                               doc.metrics->precision)));
  return preview.string();
}

void print_minimum_radius(const FitContext& f, const FitResult& result) {
  const int n = static_cast<int>(result.spheres.size());
  fmt::print("minimum radius        {:.4g} {}{}\n", result.min_radius / f.metres, f.a.units,
             f.a.radius       ? " (--radius: every sphere)"
             : f.a.min_radius ? " (--min-radius)"
             : result.min_radius < result.default_min_radius
                 ? fmt::format(" (T/4 = {:.4g} {} lowered so that {} spheres fit{}: balls of T/4 reach {:.1f} % of the "
                               "volume, balls of this radius {:.1f} %)",
                               result.default_min_radius / f.metres, f.a.units, n,
                               f.options.containment == Containment::inside ? " and reach the thin parts" : "",
                               100 * result.default_reach, 100 * result.reach)
                 : std::string(" (T/4)"));
}

// The ladder as a table on stdout and as STEM-ladder.csv and STEM-ladder.svg.
void write_ladder(const FitContext& f, const std::vector<LadderRow>& rows, const std::filesystem::path& out) {
  fmt::print("\n  N  precision  inertia error  time step   fit s\n");
  for (const auto& r : rows) {
    if (r.precision > 0)
      fmt::print("{:>3}  {:9.4f}  {:13.3f}  {:9.3g}  {:6.1f}{}\n", r.spheres, r.precision, r.inertia_error, r.time_step, r.fit_seconds,
                 r.note.empty() ? "" : "  " + r.note);
    else
      fmt::print("{:>3}  does not fit: {}\n", r.spheres, r.note);
  }
  write_file_atomically(beside(out, "-ladder.csv"), ladder_csv(rows));
  write_file_atomically(beside(out, "-ladder.svg"), ladder_svg(rows, fmt::format("{}: precision, inertia and time step against N", f.a.mesh)));
  fmt::print("the table: {} and {}\n", beside(out, "-ladder.csv").string(), beside(out, "-ladder.svg").string());
}

void run_fit(const FitArgs& a) {
  check_fit_numbers(a);
  const LengthUnit unit = parse_length_unit(a.units);
  const double s = metres_per(unit);
  const bool automatic = a.count == "auto";
  const std::vector<int> counts = automatic ? std::vector<int>{} : parse_sphere_counts(a.count, "-n", " or 'auto'");
  const bool listed = counts.size() > 1;
  if (!automatic && (a.target || a.max_spheres))
    throw Error("--target-precision and --max-spheres belong to -n auto; give -n auto, or leave them out");
  const double target = a.target.value_or(default_target_precision);
  if (automatic && !(target > 0 && target < 1))
    throw Error(fmt::format("--target-precision {} is out of range; give 0 < P < 1 (the default is {})", target, default_target_precision));
  const int max_spheres = a.max_spheres.value_or(AutoFitOptions{}.max_spheres);
  if (max_spheres < 1 || max_spheres > 1000) throw Error(fmt::format("--max-spheres {} is out of range; use 1 to 1000", max_spheres));
  const std::filesystem::path out(a.output);
  // Outputs of one command never collide with each other or with its input.
  if (!a.no_preview && std::filesystem::path(out).replace_extension(".svg") == out)
    throw Error(fmt::format("-o '{}': the clump file would be overwritten by its own .svg preview; give -o a .json "
                            "name (the preview goes beside it), or add --no-preview", a.output));
  std::vector<std::filesystem::path> outputs;  // every clump file this command writes
  if (listed)
    for (int n : counts) outputs.push_back(beside(out, fmt::format("-{}.json", n)));
  else
    outputs.push_back(out);
  for (const auto& o : outputs) {
    std::error_code same_ec;
    if (std::filesystem::exists(o, same_ec) && std::filesystem::equivalent(o, a.mesh, same_ec))
      throw Error(fmt::format("-o '{}' is the input mesh: writing the clump there would destroy it; choose another "
                              "output path", o.string()));
    check_output_path(o);  // before the fit's minutes, not after them
    if (!a.no_preview) check_output_path(std::filesystem::path(o).replace_extension(".svg"));
  }
  if (automatic || listed) check_output_path(beside(out, "-ladder.csv")), check_output_path(beside(out, "-ladder.svg"));

  Mesh mesh = load_mesh_warned(a.mesh, a.units);
  std::string warning;
  require_closed_solid(mesh, fmt::format("'{}'", a.mesh), &warning);
  if (!warning.empty()) warn(warning);

  FitOptions opt;
  opt.min_radius = a.min_radius.value_or(0) * s;  // 0: the fitter's default
  opt.radius = a.radius.value_or(0) * s;          // 0: spheres of many sizes
  opt.no_overlap = a.no_overlap;
  opt.containment_tolerance = a.tolerance.value_or(0) * s;
  opt.waviness_weight = a.waviness;
  opt.inertia_weight = a.inertia;
  opt.containment = a.containment == "free" ? Containment::free : Containment::inside;
  opt.seed = a.seed;
  opt.volume_samples = a.volume_samples;
  opt.surface_samples = a.surface_samples;
  opt.allow_components = a.allow_components;
  opt.threads = a.threads;
  ProgressLine line(a.quiet);
  opt.progress = [&line](const FitProgress& p) {
    line.show(fmt::format("N={:<3} start {}/2  stage {}/{}  eval {:5}  objective {:.5f}  precision~{:.4f}", p.spheres, p.start, p.stage,
                          p.stages, p.evaluations, p.objective, p.precision_estimate));
  };
  const ClumpFitter fitter(mesh, opt);
  FitContext f{a, mesh, opt, {}, {a.shear_modulus, a.poisson}, s};
  if (!a.mass.empty()) f.mass.mass = parse_mass(a.mass);
  f.mass.density = a.density;

  if (listed) {
    // Each count fitted, written as STEM-N.json, and the table of all.
    std::vector<LadderRow> rows;
    for (std::size_t k = 0; k < counts.size(); ++k) {
      const FitResult result = fitter.fit(counts[k]);
      const ClumpDocument doc = fitted_document(f, result, std::to_string(counts[k]), nullptr);
      const std::string preview = write_fitted(f, doc, outputs[k]);
      line.say(fmt::format("  N={:<3} precision {:.4f}  ({:.2f} s): {}{}", counts[k], doc.metrics->precision, result.seconds,
                           outputs[k].string(), preview.empty() ? "" : " and " + preview));
      rows.push_back(ladder_row(doc, result.seconds));
    }
    write_ladder(f, rows, out);
    return;
  }

  FitResult result;
  std::optional<AutoFit> search;
  if (automatic) {
    AutoFitOptions ao;
    ao.max_spheres = max_spheres;
    ao.on_fit = [&line](int count, double precision) {
      line.say(fmt::format("  N={:<3} {}", count, precision > 0 ? fmt::format("precision {:.4f}", precision) : std::string("does not fit")));
    };
    if (!a.target) line.say(fmt::format("target precision {} (the default; --target-precision to choose)", default_target_precision));
    search = fit_to_precision(fitter, target, ao);
    if (search->target_beyond_reach)
      warn(fmt::format("precision {} is beyond what inside containment can reach here: spheres of the minimum radius "
                       "inside the mesh reach only {:.4f} of its volume, and the precision is at most that; the climb "
                       "ended by its other rules (use --containment free or a smaller --min-radius to reach further)",
                       target, search->reach_bound));
    result = search->fit;
    if (!search->reached)
      warn(fmt::format("precision {} not reached: {}; writing the best fit found, N = {} (precision {:.4f}); for more, "
                       "use --containment free{}{}",
                       target, search->stopped, search->spheres, search->precision,
                       a.min_radius ? " or a smaller --min-radius" : "",
                       search->rule == "largest count" ? ", or a larger --max-spheres" : ""));
  } else {
    result = fitter.fit(counts.front());
  }
  const int n = static_cast<int>(result.spheres.size());
  const ClumpDocument doc = fitted_document(f, result, a.count, search ? &*search : nullptr);
  if (!automatic) line.say(fmt::format("  N={:<3} precision {:.4f}  ({:.2f} s)", n, doc.metrics->precision, result.seconds));
  const std::string preview = write_fitted(f, doc, out);
  print_minimum_radius(f, result);
  print_clump_summary(doc, unit);
  fmt::print("wrote {}{}\n", a.output, preview.empty() ? "" : " and " + preview);
  if (search) {
    std::vector<LadderRow> rows;
    for (const auto& step : search->tried) {
      if (step.error.empty()) {
        rows.push_back(ladder_row(fitted_document(f, step.fit, std::to_string(step.spheres), nullptr), step.fit.seconds));
        if (step.spheres == search->spheres) rows.back().note = "chosen";
      } else {
        rows.push_back({.spheres = step.spheres, .note = step.error});
      }
    }
    std::sort(rows.begin(), rows.end(), [](const LadderRow& x, const LadderRow& y) { return x.spheres < y.spheres; });
    write_ladder(f, rows, out);
  }
}

}  // namespace

double parse_mass(const std::string& text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    throw Error(fmt::format("--mass '{}' is not a number; write e.g. 2.7mg, 0.0027g or 2.7e-6kg", text));
  }
  const std::string unit = text.substr(used);
  if (unit.empty())
    throw Error(fmt::format("--mass '{}' has no unit; write it with one: {}mg, {}g or {}kg", text, text, text, text));
  const double k = unit == "kg" ? 1.0 : unit == "g" ? 1e-3 : unit == "mg" ? 1e-6 : -1.0;
  if (k < 0) throw Error(fmt::format("--mass unit '{}' is unknown; use kg, g or mg", unit));
  return checked(v * k, particle_mass_bound, fmt::format("--mass ({})", text));
}

void add_fit_command(CLI::App& app, Status&) {
  auto a = std::make_shared<FitArgs>();
  CLI::App* cmd = app.add_subcommand("fit", "fit an N-sphere clump to a closed mesh and write the clump file");
  cmd->add_option("MESH", a->mesh, "closed mesh (any format assimp reads)")->required();
  cmd->add_option("-n,--spheres", a->count, "sphere count; a list (9,15,28: each written as OUT-N.json, with a table of all); or "
                                            "'auto' (the smallest N reaching --target-precision)")
      ->required();
  cmd->add_option("-o,--output", a->output, "clump file to write (JSON, SI units); a preview .svg goes beside it")
      ->required();
  add_units_option(*cmd, a->units);
  cmd->add_option("--min-radius", a->min_radius,
                  "smallest sphere radius, mesh units (default T/4, lowered for N when N such spheres do not fit; sets "
                  "the DEM time step)");
  cmd->add_option("--radius", a->radius, "one radius for every sphere, mesh units (default: each its own, from --min-radius up)");
  cmd->add_flag("--no-overlap", a->no_overlap,
                "spheres touch but do not overlap (a breakable clump for bonded-particle models: the union is the sum "
                "of the spheres)");
  cmd->add_option("--containment", a->containment, "inside: no sphere sticks out past the tolerance; free: no limit")
      ->check(CLI::IsMember({"inside", "free"}))
      ->default_val("inside");
  cmd->add_option("--tolerance", a->tolerance, "how far a sphere may stick out, mesh units (default 1% of r_eq)");
  cmd->add_option("--waviness-weight", a->waviness, "weight of the surface-waviness term")->default_val(fit_defaults.waviness_weight);
  cmd->add_option("--inertia-weight", a->inertia, "weight of the inertia-mismatch term")->default_val(fit_defaults.inertia_weight);
  cmd->add_option("--target-precision", a->target,
                  fmt::format("with -n auto: the smallest N reaching this precision (default {})", default_target_precision));
  cmd->add_option("--max-spheres", a->max_spheres, "with -n auto: the largest N tried (default 100)");
  cmd->add_option("--mass", a->mass, "mass of one real particle: 2.7mg, 0.0027g or 2.7e-6kg");
  cmd->add_option("--density", a->density, "density of the real particle, kg/m^3 (default 1000)");
  cmd->add_option("--shear-modulus", a->shear_modulus, "G for the stated Rayleigh time step, Pa")->default_val(material_defaults.shear_modulus);
  cmd->add_option("--poisson", a->poisson, "Poisson ratio for the stated time step")->default_val(material_defaults.poisson_ratio);
  cmd->add_option("--seed", a->seed, "random seed (same input and seed give the same clump)")->default_val(fit_defaults.seed)->check(seed_number);
  cmd->add_option("--volume-samples", a->volume_samples, "volume samples of the objective")->default_val(fit_defaults.volume_samples);
  cmd->add_option("--surface-samples", a->surface_samples, "surface samples of the objective")->default_val(fit_defaults.surface_samples);
  cmd->add_option("--threads", a->threads, "threads for the fit's two starts (0: every core); the clump does not depend on it")
      ->default_val(fit_defaults.threads)->check(thread_range);
  cmd->add_flag("--allow-components", a->allow_components,
                "fit a mesh of several separate solids as one rigid body (default: refused; see `mesh split`)");
  cmd->add_flag("--no-preview", a->no_preview, "do not write the .svg preview");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress output");
  cmd->callback([a] { run_fit(*a); });
}

}  // namespace clumpkit::cli
