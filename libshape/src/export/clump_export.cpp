#include "clumpkit/shape/clump_export.hpp"

#include "clumpkit/atomic_file.hpp"
#include "clumpkit/error.hpp"
#include "export_common.hpp"

#include <cmath>
#include <numbers>

namespace clumpkit::shape {

namespace {
constexpr ExportTarget targets[] = {ExportTarget::liggghts, ExportTarget::lammps,     ExportTarget::yade,
                                    ExportTarget::edem,     ExportTarget::pfc,        ExportTarget::mercurydpm,
                                    ExportTarget::chrono,   ExportTarget::demengine,  ExportTarget::kratos,
                                    ExportTarget::csv,      ExportTarget::vtp,        ExportTarget::stl};
}

std::string to_string(ExportTarget t) {
  switch (t) {
    case ExportTarget::liggghts: return "liggghts";
    case ExportTarget::lammps: return "lammps";
    case ExportTarget::yade: return "yade";
    case ExportTarget::edem: return "edem";
    case ExportTarget::pfc: return "pfc";
    case ExportTarget::mercurydpm: return "mercurydpm";
    case ExportTarget::chrono: return "chrono";
    case ExportTarget::demengine: return "demengine";
    case ExportTarget::kratos: return "kratos";
    case ExportTarget::csv: return "csv";
    case ExportTarget::vtp: return "vtp";
    case ExportTarget::stl: return "stl";
  }
  return "?";
}

std::vector<ExportTarget> all_export_targets() { return {std::begin(targets), std::end(targets)}; }

ExportTarget parse_export_target(const std::string& name) {
  std::string list;
  for (ExportTarget t : targets) {
    if (to_string(t) == name) return t;
    list += (list.empty() ? "" : ", ") + to_string(t);
  }
  throw Error(fmt::format("unknown export target '{}'; use one of {} or all", name, list));
}

ExportResult export_clump(const ClumpDocument& doc, ExportTarget target, const ExportOptions& options) {
  using namespace exporter;
  const Scaled c = scaled_clump(doc, options);
  switch (target) {
    case ExportTarget::liggghts: return liggghts(c);
    case ExportTarget::lammps: return lammps(c);
    case ExportTarget::yade: return yade(c);
    case ExportTarget::edem: return edem(c);
    case ExportTarget::pfc: return pfc(c);
    case ExportTarget::mercurydpm: return mercurydpm(c);
    case ExportTarget::chrono: return chrono(c);
    case ExportTarget::demengine: return demengine(c);
    case ExportTarget::kratos: return kratos(c);
    case ExportTarget::csv: return csv(c);
    case ExportTarget::vtp: return vtp(c);
    case ExportTarget::stl: return stl(c);
  }
  throw Error("unknown export target");
}

std::vector<std::filesystem::path> write_export(const ExportResult& result, const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> paths;
  for (const auto& f : result.files) {
    const auto path = dir / f.name;
    std::error_code ec;
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
    write_file_atomically(path, f.contents);
    paths.push_back(path);
  }
  return paths;
}

namespace exporter {

Scaled scaled_clump(const ClumpDocument& doc, const ExportOptions& o) {
  if (!(o.scale > 0 && std::isfinite(o.scale))) throw Error(fmt::format("the export scale must be positive (got {})", o.scale));
  if (o.density && !(*o.density > 0 && std::isfinite(*o.density)))
    throw Error(fmt::format("the export density must be positive, kg/m^3 (got {})", *o.density));
  const Clump& k = doc.clump;
  Scaled c;
  c.name = o.name;
  if (o.template_index < 1 || o.template_index > 100)
    throw Error(fmt::format("template index {} is out of range 1 to 100", o.template_index));
  c.template_index = o.template_index;
  if (o.surface_in_mesh_frame && o.scale != 1)
    throw Error("the union surface in the mesh's frame is the clump at its own size: give --frame mesh without --scale or --sizes");
  c.body_from_mesh_rotation = k.rotation, c.body_from_mesh_translation = k.translation;
  c.surface_unit = o.surface_unit, c.surface_in_mesh_frame = o.surface_in_mesh_frame;
  const double s = o.scale;
  for (const auto& sp : k.spheres) c.spheres.push_back({sp.centre * s, sp.radius * s});
  c.volume = k.union_unit.volume * s * s * s;                 // V ~ s^3
  c.density = o.density.value_or(k.density);
  c.mass = c.density * c.volume;
  c.moments = c.density * k.principal_moments * std::pow(s, 5);  // I ~ s^5 at fixed density
  c.inertia = c.moments.asDiagonal();
  c.equivalent_diameter = std::cbrt(6 * c.volume / std::numbers::pi);
  return c;
}

std::string header(const Scaled& c, const std::string& cm, const std::string& tensor_order, const std::string& extra) {
  std::string h;
  const auto line = [&](const std::string& text) { h += cm + " " + text + "\n"; };
  line(fmt::format("clumpkit clump '{}': {} spheres", c.name, c.count()));
  line("units: SI (m, kg, kg/m^3, kg m^2)");
  line("frame: body frame, origin at the centre of mass of the sphere union, axes along its principal axes, "
       "I1 <= I2 <= I3, right-handed");
  line(fmt::format("mass {} kg, union volume {} m^3, density {} kg/m^3 (exact union, overlaps counted once)",
                   num(c.mass), num(c.volume), num(c.density)));
  line(fmt::format("principal moments {} {} {} kg m^2; inertia given as {}", num(c.moments[0]), num(c.moments[1]),
                   num(c.moments[2]), tensor_order));
  line("quaternions, where used: scalar first (w, x, y, z)");
  if (!extra.empty()) line(extra);
  return h;
}

}  // namespace exporter
}  // namespace clumpkit::shape
