// clumpkit fit MESH -n N|auto -o CLUMP.json
#include "cli.hpp"
#include "progress_line.hpp"
#include "clumpkit/bounds.hpp"
#include "clumpkit/atomic_file.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump_document.hpp"
#include "clumpkit/shape/fit_auto.hpp"
#include "clumpkit/shape/fit_clump.hpp"
#include "clumpkit/shape/mesh_health.hpp"
#include "clumpkit/shape/mesh_io.hpp"
#include "clumpkit/shape/mesh_properties.hpp"
#include "clumpkit/shape/preview_svg.hpp"
#include "report.hpp"

#include <fmt/format.h>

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
  std::optional<double> min_radius, tolerance, density;  // not given: the documented defaults
  double waviness = fit_defaults.waviness_weight, inertia = fit_defaults.inertia_weight, target = 0;
  double shear_modulus = material_defaults.shear_modulus, poisson = material_defaults.poisson_ratio;
  std::uint64_t seed = fit_defaults.seed;
  int volume_samples = fit_defaults.volume_samples, surface_samples = fit_defaults.surface_samples;
  int threads = fit_defaults.threads;
  bool no_preview = false, quiet = false, allow_components = false;
};

// Every number of the command checked before any work, with the bound of its kind.
void check_fit_numbers(const FitArgs& a) {
  if (a.density) checked(*a.density, density_bound, "--density");
  checked(a.shear_modulus, shear_modulus_bound, "--shear-modulus");
  checked(a.poisson, poisson_ratio_bound, "--poisson");
  checked(a.waviness, objective_weight_bound, "--waviness-weight");
  checked(a.inertia, objective_weight_bound, "--inertia-weight");
  if (a.threads < 0 || a.threads > 256)
    throw Error(fmt::format("--threads must lie in 0 to 256 (got {}); 0 uses every core", a.threads));
  if (a.min_radius && !(std::isfinite(*a.min_radius) && *a.min_radius > 0))
    throw Error(fmt::format("--min-radius must be a positive length in mesh units (got {}); leave it out for the "
                            "default (T/4, lowered for N when N spheres of T/4 do not fit)", *a.min_radius));
  if (a.tolerance && !(std::isfinite(*a.tolerance) && *a.tolerance >= 0))
    throw Error(fmt::format("--tolerance must be a length >= 0 in mesh units (got {}); leave it out for the default "
                            "1% of r_eq", *a.tolerance));
}

void run_fit(const FitArgs& a) {
  check_fit_numbers(a);
  const LengthUnit unit = parse_length_unit(a.units);
  const double s = metres_per(unit);
  const bool automatic = a.count == "auto";
  int n = 0;
  if (!automatic) {
    try {
      std::size_t used = 0;
      n = std::stoi(a.count, &used);
      if (used != a.count.size()) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw Error(fmt::format("-n '{}' is not a sphere count; give a whole number or 'auto'", a.count));
    }
    if (n < 1 || n > 1000) throw Error(fmt::format("-n {} is out of range; use 1 to 1000 spheres", n));
  } else if (!(a.target > 0 && a.target < 1)) {
    throw Error("-n auto needs --target-precision P with 0 < P < 1 (e.g. 0.95)");
  }
  const std::filesystem::path out(a.output);
  // Outputs of one command never collide with each other or with its input.
  if (!a.no_preview && std::filesystem::path(out).replace_extension(".svg") == out)
    throw Error(fmt::format("-o '{}': the clump file would be overwritten by its own .svg preview; give -o a .json "
                            "name (the preview goes beside it), or add --no-preview", a.output));
  std::error_code same_ec;
  if (std::filesystem::exists(out, same_ec) && std::filesystem::equivalent(out, a.mesh, same_ec))
    throw Error(fmt::format("-o '{}' is the input mesh: writing the clump there would destroy it; choose another "
                            "output path", a.output));
  check_output_path(out);  // before the fit's minutes, not after them
  if (!a.no_preview) check_output_path(std::filesystem::path(out).replace_extension(".svg"));

  Mesh mesh = load_mesh(a.mesh, unit);
  std::string warning;
  require_closed_solid(mesh, fmt::format("'{}'", a.mesh), &warning);
  if (!warning.empty()) warn(warning);

  FitOptions opt;
  opt.min_radius = a.min_radius.value_or(0) * s;  // 0: the fitter's default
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
  MassSpec spec;
  if (!a.mass.empty()) spec.mass = parse_mass(a.mass);
  spec.density = a.density;
  const TimeStepMaterial material{a.shear_modulus, a.poisson};

  FitResult result;
  std::optional<AutoFit> search;
  if (automatic) {
    AutoFitOptions ao;
    ao.on_fit = [&line](int count, double precision) {
      line.say(fmt::format("  N={:<3} {}", count, precision > 0 ? fmt::format("precision {:.4f}", precision) : std::string("does not fit")));
    };
    search = fit_to_precision(fitter, a.target, ao);
    result = search->fit;
    n = search->spheres;
    if (!search->reached)
      warn(fmt::format("precision {} not reached: {}; writing the best fit found, N = {} (precision {:.4f}); for more, "
                       "use --containment free{}",
                       a.target, search->stopped, n, search->precision,
                       a.min_radius ? " or a smaller --min-radius" : ""));
  } else {
    result = fitter.fit(n);
  }
  ClumpDocument doc = make_clump_document(mesh, result.spheres, spec, material);
  if (!automatic) line.say(fmt::format("  N={:<3} precision {:.4f}  ({:.2f} s)", n, doc.metrics->precision, result.seconds));
  if (result.min_radius < result.default_min_radius)
    doc.notes.push_back(fmt::format("minimum radius {:.4g} {}: spheres of the default T/4 ({:.4g} {}) do not fit {} "
                                    "times or cannot reach {:.0f} % of the volume, so it was lowered (it sets the DEM "
                                    "time step)",
                                    result.min_radius / s, a.units, result.default_min_radius / s, a.units, n,
                                    100 * fit_defaults.min_reach));
  for (const std::string& note : fit_notes(result)) doc.notes.push_back(note);
  doc.source_mesh.path = a.mesh;
  doc.source_mesh.hash_fnv1a64 = file_hash(a.mesh);
  doc.source_mesh.file_units = a.units;
  doc.source_mesh.properties = mesh_properties(mesh);
  FitRecord record = fit_record(result, opt);
  record.n = a.count;
  record.target_precision = a.target;
  if (search) record.target_reached = search->reached;
  doc.fit = record;
  write_clump_file(out, doc);
  std::string preview;
  if (!a.no_preview) {
    preview = std::filesystem::path(out).replace_extension(".svg").string();
    write_file_atomically(preview, clump_preview_svg(doc.clump, &mesh,
                                                     fmt::format("{}: {} spheres, precision {:.3f}", a.mesh, n,
                                                                 doc.metrics->precision)));
  }
  fmt::print("minimum radius        {:.4g} {}{}\n", result.min_radius / s, a.units,
             a.min_radius ? " (--min-radius)"
             : result.min_radius < result.default_min_radius
                 ? fmt::format(" (T/4 = {:.4g} {} lowered so that {} spheres fit and reach {:.0f} % of the volume)",
                               result.default_min_radius / s, a.units, n, 100 * fit_defaults.min_reach)
                 : std::string(" (T/4)"));
  print_clump_summary(doc, unit);
  fmt::print("wrote {}{}\n", a.output, preview.empty() ? "" : " and " + preview);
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
  cmd->add_option("-n,--spheres", a->count, "sphere count, or 'auto' with --target-precision")->required();
  cmd->add_option("-o,--output", a->output, "clump file to write (JSON, SI units); a preview .svg goes beside it")
      ->required();
  add_units_option(*cmd, a->units);
  cmd->add_option("--min-radius", a->min_radius,
                  "smallest sphere radius, mesh units (default T/4, lowered for N when N such spheres do not fit; sets "
                  "the DEM time step)");
  cmd->add_option("--containment", a->containment, "inside: no sphere sticks out past the tolerance; free: no limit")
      ->check(CLI::IsMember({"inside", "free"}))
      ->default_val("inside");
  cmd->add_option("--tolerance", a->tolerance, "how far a sphere may stick out, mesh units (default 1% of r_eq)");
  cmd->add_option("--waviness-weight", a->waviness, "weight of the surface-waviness term")->default_val(fit_defaults.waviness_weight);
  cmd->add_option("--inertia-weight", a->inertia, "weight of the inertia-mismatch term")->default_val(fit_defaults.inertia_weight);
  cmd->add_option("--target-precision", a->target, "with -n auto: the smallest N reaching this precision");
  cmd->add_option("--mass", a->mass, "mass of one real particle: 2.7mg, 0.0027g or 2.7e-6kg");
  cmd->add_option("--density", a->density, "density of the real particle, kg/m^3 (default 1000)");
  cmd->add_option("--shear-modulus", a->shear_modulus, "G for the stated Rayleigh time step, Pa")->default_val(material_defaults.shear_modulus);
  cmd->add_option("--poisson", a->poisson, "Poisson ratio for the stated time step")->default_val(material_defaults.poisson_ratio);
  cmd->add_option("--seed", a->seed, "random seed (same input and seed give the same clump)")->default_val(fit_defaults.seed);
  cmd->add_option("--volume-samples", a->volume_samples, "volume samples of the objective")->default_val(fit_defaults.volume_samples);
  cmd->add_option("--surface-samples", a->surface_samples, "surface samples of the objective")->default_val(fit_defaults.surface_samples);
  cmd->add_option("--threads", a->threads, "threads for the fit's two starts (0: every core); the clump does not depend on it")
      ->default_val(fit_defaults.threads);
  cmd->add_flag("--allow-components", a->allow_components,
                "fit a mesh of several separate solids as one rigid body (default: refused; see `mesh split`)");
  cmd->add_flag("--no-preview", a->no_preview, "do not write the .svg preview");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress output");
  cmd->callback([a] { run_fit(*a); });
}

}  // namespace clumpkit::cli
