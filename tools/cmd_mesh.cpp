// clumpkit mesh info | check | repair | seed
#include "cli.hpp"
#include "clumpkit/atomic_file.hpp"
#include "clumpkit/bounds.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/mesh_health.hpp"
#include "clumpkit/shape/mesh_io.hpp"
#include "clumpkit/shape/mesh_properties.hpp"
#include "clumpkit/shape/mesh_repair.hpp"
#include "clumpkit/shape/mesh_report.hpp"
#include "clumpkit/shape/mesh_split.hpp"
#include "clumpkit/shape/seed_shapes.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

namespace clumpkit::cli {
namespace {

using namespace clumpkit::shape;

struct MeshArgs {
  std::string file, units = "mm", output, kind;
  bool json = false;
  std::optional<double> length, width, thickness;  // mm; not given: the kind's
  double alpha = 0, offset = 0, weld = 0;       // mesh units, 0 = default
  bool no_wrap = false, force = false;
  int rings = 0, segments = 0;
};

Mesh load_with_warnings(const MeshArgs& a) { return load_mesh_warned(a.file, a.units); }

std::string yes_no(bool b) { return b ? "yes" : "no"; }

void print_health(const MeshHealth& h) {
  fmt::print("health\n");
  fmt::print("  watertight          {}\n", yes_no(h.watertight()));
  fmt::print("  manifold            {}\n", yes_no(h.manifold()));
  fmt::print("  orientation         {}\n", !h.consistently_oriented() ? "inconsistent"
                                            : h.inverted()             ? "inward (inverted)"
                                            : h.watertight()           ? "outward"
                                                                       : "consistent (open mesh)");
  fmt::print("  self-intersections  {}\n",
             h.self_intersection_checked ? fmt::format("{}", h.self_intersecting_pairs) : std::string("not checked"));
  fmt::print("  degenerate faces    {}\n", h.degenerate_faces);
  fmt::print("  border edges        {}\n", h.border_edges);
  fmt::print("  components          {}\n", h.components);
  fmt::print("  closed solid        {}\n", yes_no(h.closed_solid()));
}

void mesh_info(const MeshArgs& a) {
  Mesh m = load_with_warnings(a);
  const MeshHealth h = mesh_health(m);
  if (h.inverted()) {
    warn(a.file + ": the faces point inward; properties are given for the outward-oriented mesh");
    flip_orientation(m);
  }
  // An open mesh encloses no volume of its own: its border is closed by a fan to its centroid for the
  // volume, centroid and inertia (as `mesh repair` measures it), the area is the surface's.
  const bool open = !h.watertight();
  MeshProperties p = mesh_properties(open ? closed_by_fans(m) : m);
  if (open) p.area = surface_area(m);
  if (a.json) {
    std::cout << mesh_info_json(p, h, a.file, a.units, open);
    return;
  }
  const double k = 1.0 / metres_per(parse_length_unit(a.units));
  const std::string u = a.units;
  fmt::print("mesh {}  (coordinates read as {}; {} vertices, {} faces)\n", a.file, u, m.vertices.size(), m.faces.size());
  fmt::print("volume                {:.6g} {}^3{}\n", p.volume * k * k * k, u,
             open ? "   (open mesh: its border closed by a fan to its centroid)" : "");
  fmt::print("surface area          {:.6g} {}^2\n", p.area * k * k, u);
  fmt::print("centroid              ({:.6g}, {:.6g}, {:.6g}) {}\n", p.centroid.x() * k, p.centroid.y() * k,
             p.centroid.z() * k, u);
  const double k5 = std::pow(k, 5);
  fmt::print("inertia tensor        (unit density, about the centroid, {}^5)\n", u);
  for (int r = 0; r < 3; ++r)
    fmt::print("                      [{:12.6g} {:12.6g} {:12.6g}]\n", p.inertia(r, 0) * k5, p.inertia(r, 1) * k5,
               p.inertia(r, 2) * k5);
  fmt::print("principal moments     {:.6g}  {:.6g}  {:.6g} {}^5\n", p.principal.moments[0] * k5,
             p.principal.moments[1] * k5, p.principal.moments[2] * k5, u);
  for (int c = 0; c < 3; ++c)
    fmt::print("principal axis {}      ({:+.6f}, {:+.6f}, {:+.6f})\n", c + 1, p.principal.axes(0, c),
               p.principal.axes(1, c), p.principal.axes(2, c));
  fmt::print("dimensions L x W x T  {:.6g} x {:.6g} x {:.6g} {}\n", p.dimensions.length * k, p.dimensions.width * k,
             p.dimensions.thickness * k, u);
  fmt::print("equivalent diameter   {:.6g} {}\n", p.equivalent_diameter * k, u);
  fmt::print("sphericity            {:.4f}\n", p.sphericity);
  print_health(h);
}

void mesh_check(const MeshArgs& a, Status& status) {
  const Mesh m = load_with_warnings(a);
  const MeshHealth h = mesh_health(m);
  if (h.closed_solid()) {
    const std::size_t solids = h.components == 1 ? 1 : split_solids(m).size();
    fmt::print("{}: valid closed solid ({} faces, {} component{}, {} separate solid{})\n", a.file, h.faces,
               h.components, h.components == 1 ? "" : "s", solids, solids == 1 ? "" : "s");
    if (solids > 1)
      fmt::print("  note: {} separate solids are {} particles, not one clump; `clumpkit mesh split` writes each\n",
                 solids, solids);
    return;
  }
  fmt::print("{}: not a valid closed solid\n", a.file);
  for (const auto& p : h.problems()) fmt::print("  - {}\n", p);
  status.code = 1;
}

void mesh_repair(const MeshArgs& a) {
  const Mesh m = load_with_warnings(a);
  const double s = metres_per(parse_length_unit(a.units));
  RepairOptions opt;
  opt.alpha = a.alpha * s;
  opt.offset = a.offset * s;
  opt.weld_tolerance = a.weld * s;
  opt.allow_wrap = !a.no_wrap;
  opt.force = a.force;
  RepairReport rep;
  const Mesh out = repair_mesh(m, opt, &rep);
  if (!rep.after.closed_solid()) {
    std::string list;
    for (const auto& p : rep.after.problems()) list += "\n  - " + p;
    throw Error(fmt::format("'{}' could not be repaired into a closed solid (nothing written):{}{}", a.file, list,
                            a.no_wrap ? "\n  drop --no-wrap to allow alpha wrapping" : ""));
  }
  save_mesh(out, a.output, parse_length_unit(a.units));
  const double k3 = std::pow(1.0 / s, 3);
  for (const auto& act : rep.actions) fmt::print("  - {}\n", act);
  if (rep.actions.empty()) fmt::print("  - nothing to repair: the mesh is already a closed solid\n");
  const double v0 = std::abs(rep.volume_before), v1 = rep.volume_after, k2 = std::pow(1.0 / s, 2);
  fmt::print("volume {:.6g} -> {:.6g} {}^3 ({:+.3f} %){}\n", v0 * k3, v1 * k3, a.units,
             v0 > 0 ? 100.0 * (v1 - v0) / v0 : 0.0,
             rep.before.watertight() ? "" : " (input open: its border closed by a fan to its centroid)");
  fmt::print("area   {:.6g} -> {:.6g} {}^2 ({:+.3f} %)\n", rep.area_before * k2, rep.area_after * k2, a.units,
             rep.area_before > 0 ? 100.0 * (rep.area_after / rep.area_before - 1) : 0.0);
  fmt::print("wrote {} ({} faces, closed solid)\n", a.output, out.faces.size());
}

// PREFIX-1.EXT, PREFIX-2.EXT, ...: one file per solid, largest first.
void mesh_split(const MeshArgs& a) {
  Mesh m = load_with_warnings(a);
  std::string warning;
  require_closed_solid(m, fmt::format("'{}'", a.file), &warning);
  if (!warning.empty()) warn(warning);
  const std::vector<Mesh> solids = split_solids(m);
  const std::filesystem::path out(a.output);
  const auto name = [&](std::size_t i) {
    return (out.parent_path() / fmt::format("{}-{}{}", out.stem().string(), i + 1, out.extension().string())).string();
  };
  for (std::size_t i = 0; i < solids.size(); ++i) check_output_path(name(i));
  const double k3 = std::pow(1.0 / metres_per(parse_length_unit(a.units)), 3);
  for (std::size_t i = 0; i < solids.size(); ++i) {
    save_mesh(solids[i], name(i), parse_length_unit(a.units));
    fmt::print("wrote {} ({} faces, volume {:.6g} {}^3)\n", name(i), solids[i].faces.size(),
               mesh_properties(solids[i]).volume * k3, a.units);
  }
  if (solids.size() == 1) fmt::print("the mesh is one solid: nothing to split\n");
}

void mesh_seed(const MeshArgs& a) {
  SeedShape s = seed_defaults(parse_seed_kind(a.kind));
  constexpr double mm = 1e-3;
  if (a.length) s.length = checked(*a.length * mm, seed_dimension_bound, "--length (mm)");
  if (a.width) s.width = checked(*a.width * mm, seed_dimension_bound, "--width (mm)");
  if (a.thickness) s.thickness = checked(*a.thickness * mm, seed_dimension_bound, "--thickness (mm)");
  SeedResolution res;
  if (a.rings != 0 && (a.rings < 4 || a.rings > 2000))
    throw Error(fmt::format("--rings {} is out of range; use 4 to 2000 stations (default 120)", a.rings));
  if (a.segments != 0 && (a.segments < 8 || a.segments > 2000))
    throw Error(fmt::format("--segments {} is out of range; use 8 to 2000 points (default 72)", a.segments));
  if (a.rings > 0) res.rings = a.rings;
  if (a.segments > 0) res.segments = a.segments;
  const Mesh m = make_seed(s, res);
  save_mesh(m, a.output, LengthUnit::mm);
  const MeshProperties p = mesh_properties(m);
  fmt::print("{} seed: L {:.4f} x W {:.4f} x T {:.4f} mm, volume {:.4f} mm^3, {} faces -> {} (units: mm)\n", a.kind,
             p.dimensions.length / mm, p.dimensions.width / mm, p.dimensions.thickness / mm,
             p.volume / (mm * mm * mm), m.faces.size(), a.output);
}

}  // namespace

void add_mesh_command(CLI::App& app, Status& status) {
  auto args = std::make_shared<MeshArgs>();
  CLI::App* mesh = app.add_subcommand("mesh", "load, check, repair, measure and make meshes");
  mesh->require_subcommand(1);

  CLI::App* info = mesh->add_subcommand("info", "volume, area, inertia, principal dimensions and health of a mesh");
  info->add_option("FILE", args->file, "mesh file (any format assimp reads)")->required();
  add_units_option(*info, args->units);
  info->add_flag("--json", args->json, "print one JSON object in SI units");
  info->callback([args] { mesh_info(*args); });

  CLI::App* check = mesh->add_subcommand("check", "exit 0 if the mesh is a valid closed solid, else 1 and the problems");
  check->add_option("FILE", args->file, "mesh file")->required();
  add_units_option(*check, args->units);
  check->callback([args, &status] { mesh_check(*args, status); });

  CLI::App* repair = mesh->add_subcommand("repair", "fix a mesh into a closed solid (exact fixes, else alpha wrap)");
  repair->add_option("FILE", args->file, "mesh file")->required();
  repair->add_option("-o,--output", args->output, "output mesh (.stl .obj .ply .off)")->required();
  add_units_option(*repair, args->units);
  repair->add_option("--weld", args->weld, "merge vertices closer than this (mesh units; default exact duplicates)");
  repair->add_option("--alpha", args->alpha, "alpha-wrap radius (mesh units; default the larger of bounding diagonal/100 and 1.5x the widest hole)");
  repair->add_option("--offset", args->offset, "alpha-wrap offset (mesh units; default bounding diagonal/3000)");
  repair->add_flag("--no-wrap", args->no_wrap, "never alpha-wrap; fail if exact fixes are not enough");
  repair->add_flag("--force", args->force,
                   "write the result even when it changes the volume by more than 10 % or the area by more than 25 %");
  repair->callback([args] { mesh_repair(*args); });

  CLI::App* split = mesh->add_subcommand("split", "write each separate solid of a mesh to a file of its own");
  split->add_option("FILE", args->file, "closed mesh")->required();
  split->add_option("-o,--output", args->output, "PREFIX.EXT: writes PREFIX-1.EXT, PREFIX-2.EXT, ... largest first")
      ->required();
  add_units_option(*split, args->units);
  split->callback([args] { mesh_split(*args); });

  CLI::App* seed = mesh->add_subcommand("seed", "write a parametric, watertight seed mesh (units: mm)");
  seed->add_option("KIND", args->kind, "sesame, ellipsoid, soybean, maize, rice or wheat")->required();
  seed->add_option("--length", args->length, "length L in mm (default: the kind's)");
  seed->add_option("--width", args->width, "width W in mm");
  seed->add_option("--thickness", args->thickness, "thickness T in mm");
  seed->add_option("--rings", args->rings, "stations along the length (default 120)");
  seed->add_option("--segments", args->segments, "points around a cross-section (default 72)");
  seed->add_option("-o,--output", args->output, "output mesh (.stl .obj .ply .off)")->required();
  seed->callback([args] { mesh_seed(*args); });
}

}  // namespace clumpkit::cli
