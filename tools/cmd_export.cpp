// clumpkit export CLUMP.json --to TARGET|all [-o DIR] [--density RHO] [--scale S] [--sizes ...]
#include "cli.hpp"
#include "clumpkit/bounds.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump_export.hpp"
#include "clumpkit/shape/size_family.hpp"
#include "clumpkit/shape/clump_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

namespace clumpkit::cli {
namespace {

using namespace clumpkit::shape;

struct ExportArgs {
  std::string clump, to, dir = ".", sizes, name, units = "m", frame = "body";
  double density = 0, scale = 1;
};

void run_export(const ExportArgs& a) {
  if (a.density != 0) checked(a.density, density_bound, "--density");  // 0: not given
  checked(a.scale, length_scale_bound, "--scale");
  const ClumpDocument doc = read_clump_file(a.clump);
  std::vector<ExportTarget> targets;
  if (a.to == "all") targets = all_export_targets();
  else targets.push_back(parse_export_target(a.to));
  std::vector<SizeClass> sizes{{a.scale, 1.0}};
  if (!a.sizes.empty()) {
    sizes = parse_size_family(a.sizes);
    for (auto& s : sizes) s.scale *= a.scale;
  }
  const std::string stem = a.name.empty() ? std::filesystem::path(a.clump).stem().string() : a.name;
  // Everything is made in memory first, so a bad option writes nothing.
  std::vector<std::pair<ExportTarget, ExportResult>> results;
  std::string family = "# size family: scale factor, number fraction, mass (kg), template name\n";
  std::string distribution;  // LIGGGHTS: one particledistribution over all templates
  int index = 0;
  for (const auto& [scale, fraction] : sizes) {
    ExportOptions o;
    o.template_index = ++index;
    o.scale = scale;
    if (a.density > 0) o.density = a.density;
    // Named by its index, not its rounded scale: two classes of nearly one scale must not share files.
    o.name = sizes.size() == 1 ? stem : fmt::format("{}_size{}", stem, index);
    o.surface_unit = parse_length_unit(a.units);
    o.surface_in_mesh_frame = a.frame == "mesh";
    for (ExportTarget t : targets) results.emplace_back(t, export_clump(doc, t, o));
    const double mass = (a.density > 0 ? a.density : doc.clump.density) * doc.clump.union_unit.volume * std::pow(scale, 3);
    family += fmt::format("{:.6f} {:.6f} {:.9g} {}\n", scale, fraction, mass, o.name);
    // particledistribution/discrete weights are mass fractions: number fraction x mass.
    distribution += fmt::format(" pts_{} {:.9g}", o.name, fraction * mass);
  }
  std::error_code ec;
  std::filesystem::create_directories(a.dir, ec);
  if (!std::filesystem::is_directory(a.dir))
    throw Error(fmt::format("cannot write to '{}': it is not a directory and could not be created", a.dir));
  std::size_t files = 0;
  for (const auto& [t, r] : results) {
    const auto paths = write_export(r, a.dir);
    files += paths.size();
    for (const auto& p : paths)
      fmt::print("{:<11} {}{}\n", to_string(t), p.string(),
                 t == ExportTarget::stl ? fmt::format("  (union surface in {}, {})", a.units,
                                                      a.frame == "mesh" ? "the seed mesh's frame: it lays over the mesh"
                                                                        : "the body frame: COM at the origin, principal axes")
                                        : "");
    for (const auto& w : r.warnings) warn(w);
  }
  if (sizes.size() > 1) {
    const auto p = std::filesystem::path(a.dir) / (stem + "_sizes.txt");
    ExportResult extra{{{p.filename().string(), family}}, {}};
    if (std::find(targets.begin(), targets.end(), ExportTarget::liggghts) != targets.end()) {
      extra.files.push_back({stem + "_family.liggghts",
                             "# LIGGGHTS size family: take the particletemplate/multisphere line of every size's\n"
                             "# *.liggghts file (each has its own type and seed), then this one distribution instead\n"
                             "# of theirs, then a single `fix integr all multisphere`. Weights are mass fractions\n"
                             "# (number fraction x mass; LIGGGHTS normalises them).\n" +
                                 fmt::format("fix pdd_{} all particledistribution/discrete 32452867 {}{}\n", stem,
                                             sizes.size(), distribution)});
    }
    for (const auto& path : write_export(extra, a.dir)) fmt::print("{:<11} {}\n", "sizes", path.string()), ++files;
  }
  fmt::print("wrote {} files for {} target{} and {} size{}\n", files, targets.size(), targets.size() == 1 ? "" : "s",
             sizes.size(), sizes.size() == 1 ? "" : "s");
}

}  // namespace

void add_export_command(CLI::App& app, Status&) {
  auto a = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand("export", "write a clump for a DEM code (exact union mass and inertia)");
  cmd->add_option("CLUMP", a->clump, "clump file (JSON)")->required();
  cmd->add_option("--to", a->to,
                  "liggghts, lammps, yade, edem, pfc, mercurydpm, chrono, demengine, kratos, csv, vtp, stl, or all")
      ->required();
  cmd->add_option("-o,--output", a->dir, "output directory (created if missing)")->default_val(".");
  cmd->add_option("--density", a->density, "density on the union volume, kg/m^3 (default: the clump's effective)");
  cmd->add_option("--scale", a->scale, "length scale factor (mass x s^3, inertia x s^5)")->default_val(1.0);
  cmd->add_option("--sizes", a->sizes, "size family: 0.9,1,1.1 or normal:MEAN,SD,BINS (scale factors)");
  cmd->add_option("--name", a->name, "stem of the files (default: the clump file's)");
  cmd->add_option("--units", a->units, "length unit of the union surface (stl); the DEM files are SI")
      ->check(CLI::IsMember({"mm", "cm", "m", "in"}))
      ->default_val("m");
  cmd->add_option("--frame", a->frame, "frame of the union surface (stl): body, or mesh (the seed mesh's, to lay over it)")
      ->check(CLI::IsMember({"body", "mesh"}))
      ->default_val("body");
  cmd->callback([a] { run_export(*a); });
}

}  // namespace clumpkit::cli
