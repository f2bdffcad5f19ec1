#include "clumpkit/shape/clump_file.hpp"

#include "clumpkit/atomic_file.hpp"
#include "clumpkit/bounds.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/hash.hpp"
#include "clumpkit/input_file.hpp"
#include "json_eigen.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <type_traits>
#include <set>
#include <sstream>

namespace clumpkit::shape {
namespace {

// What the reader says of a file's metrics that it cannot vouch for (set_metrics takes them back).
const std::string unstamped_metrics_note =
    "the file's metrics carry no spheres_hash (a file of an older clumpkit, or made by hand), so nothing shows they "
    "belong to these spheres; recompute them with `clumpkit info FILE --against MESH`";
const std::string stale_metrics_note =
    "the file's metrics belonged to other spheres (edited after the fit) and were dropped; recompute them with "
    "`clumpkit info FILE --against MESH`";


nlohmann::json metrics_json(const ClumpMetrics& m) {
  return {{"precision", m.precision},
          {"dice", m.dice},
          {"iou", m.iou},
          {"volume_ratio", m.volume_ratio},
          {"inside_fraction", m.inside_fraction},
          {"coverage", m.coverage},
          {"inertia_ratio", to_json(m.inertia_ratio)},
          {"inertia_ratio_mass_matched", to_json(m.inertia_ratio_mass_matched)},
          {"com_offset", m.com_offset},
          {"surface_deviation_rms", m.surface_deviation_rms},
          {"surface_deviation_max", m.surface_deviation_max},
          {"max_protrusion", m.max_protrusion},
          {"sphere_groups", m.sphere_groups},
          {"area_ratio", m.area_ratio},
          {"sphericity", {{"clump", m.sphericity_clump}, {"mesh", m.sphericity_mesh}}},
          {"min_radius", m.min_radius},
          {"line_spacing", m.line_spacing},
          {"definitions", "shared clump-metrics.md: precision 1-|C xor T|/|T|; ratios clump/mesh; com_offset and "
                          "surface deviations and max_protrusion (max_i r_i - d(c_i), d the signed distance to the mesh) over r_eq; sphere_groups: connected groups of overlapping spheres; inertia ratios per principal moment, raw at equal density "
                          "and mass-matched (rho_eff = m_T/V_C)"}};
}

// FNV-1a of the spheres as the file writes them: what the metrics were computed for.
std::string spheres_hash(const nlohmann::json& spheres) { return hex(fnv1a(spheres.dump())); }

nlohmann::json source_mesh_json(const SourceMesh& m) {
  nlohmann::json j = nlohmann::json::object();
  const auto text = [&](const char* key, const std::string& v) {
    if (!v.empty()) j[key] = v;
  };
  text("path", m.path);
  text("hash_fnv1a64", m.hash_fnv1a64);
  text("imported_from", m.imported_from);
  text("format", m.format);
  text("file_units", m.file_units);
  if (m.properties) j["properties"] = to_json(*m.properties);
  return j;
}

nlohmann::json fit_json(const FitRecord& f) {
  nlohmann::json stages = nlohmann::json::array();
  for (const auto& s : f.stages)
    stages.push_back({{"eps", s.eps}, {"evaluations", s.evaluations}, {"objective", s.objective}, {"seconds", s.seconds}});
  nlohmann::json j = {{"spheres", f.spheres},
                     {"settings",
                      {{"n", f.n},
                       {"target_precision", f.target_precision},
                       {"target_reached", f.target_reached ? nlohmann::json(*f.target_reached) : nlohmann::json(nullptr)},
                       {"allow_components", f.allow_components},
                       {"min_radius", f.min_radius},
                       {"radius", f.radius},
                       {"no_overlap", f.no_overlap},
                       {"containment", containment_name(f.containment)},
                       {"containment_tolerance", f.containment_tolerance},
                       {"waviness_weight", f.waviness_weight},
                       {"inertia_weight", f.inertia_weight},
                       {"seed", f.seed},
                       {"volume_samples", f.volume_samples},
                       {"surface_samples", f.surface_samples}}},
                     {"algorithm", f.algorithm},
                     {"history",
                      {{"evaluations", f.evaluations},
                       {"final_objective", f.final_objective},
                       {"seconds", f.seconds},
                       {"start_kept", start_name(f.start_kept)},
                       {"stages", stages}}}};
  if (f.max_protrusion) j["max_protrusion"] = *f.max_protrusion;
  if (f.centres_moved) j["centres_moved"] = *f.centres_moved;
  if (f.reach) j["reach"] = *f.reach;
  return j;
}


nlohmann::json document_json(const ClumpDocument& doc) {
  const Clump& c = doc.clump;
  nlohmann::json spheres = nlohmann::json::array();
  for (const auto& s : c.spheres) spheres.push_back({s.centre.x(), s.centre.y(), s.centre.z(), s.radius});
  nlohmann::json j;
  j["format"] = "clumpkit-clump";
  j["version"] = clump_file_version;
  j["units"] = "SI: lengths m, volume m^3, mass kg, density kg/m^3, inertia kg m^2, time s";
  j["frame"] = "body: origin at the centre of mass of the sphere union, axes along its principal axes, "
               "I1 <= I2 <= I3, right-handed";
  j["spheres"] = spheres;
  j["body_from_mesh"] = {{"rotation", to_json(c.rotation)},
                         {"translation", to_json(c.translation)},
                         {"convention", "x_body = rotation * x_mesh + translation"}};
  j["mass_properties"] = {
      {"volume", c.union_unit.volume},
      {"density", c.density},
      {"mass", c.mass()},
      {"inertia", to_json(c.inertia())},
      {"principal_moments", to_json(Eigen::Vector3d(c.density * c.principal_moments))},
      {"area", c.union_unit.area},
      {"relative_error_bound", c.union_unit.relative_error},
      {"method", "union of spheres, overlaps counted once: exact disk-union slices integrated by Gauss-Legendre "
                 "between topology events; error bound from the 5- and 6-point rules"}};
  j["sum_of_spheres"] = {{"volume", c.sum_unit.volume},
                         {"mass", c.density * c.sum_unit.volume},
                         {"inertia", to_json(Eigen::Matrix3d(c.density * c.sum_unit.inertia))},
                         {"note", "what an engine computes if it adds the spheres up (LAMMPS default, Chrono, Yade "
                                  "discretization=0): overlaps counted every time"}};
  j["effective_density"] = c.density;
  if (doc.particle_mass) j["particle_mass"] = *doc.particle_mass;
  j["time_step"] = {{"rayleigh", rayleigh_time_step(c.min_radius(), c.density, doc.material.shear_modulus,
                                                     doc.material.poisson_ratio)},
                    {"min_radius", c.min_radius()},
                    {"material", {{"density", c.density},
                                  {"shear_modulus", doc.material.shear_modulus},
                                  {"poisson_ratio", doc.material.poisson_ratio}}},
                    {"formula", "T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766), R the smallest sphere"}};
  if (doc.metrics) {
    j["metrics"] = metrics_json(*doc.metrics);
    j["metrics"]["spheres_hash"] = spheres_hash(spheres);  // a hand edit of the spheres makes them stale
  }
  j["notes"] = doc.notes;
  j["source_mesh"] = source_mesh_json(doc.source_mesh);
  j["fit"] = doc.fit ? fit_json(*doc.fit) : nlohmann::json::object();
  return j;
}

}  // namespace

void set_metrics(ClumpDocument& doc, const ClumpMetrics& metrics) {
  doc.metrics = metrics;
  std::erase_if(doc.notes, [](const std::string& n) { return n == unstamped_metrics_note || n == stale_metrics_note; });
}

void add_layout_notes(ClumpDocument& doc) {
  for (std::string& note : sphere_layout_notes(doc.clump.spheres))
    if (std::find(doc.notes.begin(), doc.notes.end(), note) == doc.notes.end()) doc.notes.push_back(std::move(note));
}

std::string clump_file_text(const ClumpDocument& doc) { return document_json(doc).dump(2) + "\n"; }

void write_clump_file(const std::filesystem::path& path, const ClumpDocument& doc) {
  write_file_atomically(path, clump_file_text(doc));
}

namespace {

// A string, a number or a flag of a record block, `fallback` when absent; a value of another
// type, a whole number out of its type's range or a fraction where a whole number belongs is an
// error naming the key (a hand edit), not a crash or a wrapped number (1e300 read as -2147483648).
template <class T>
T record_value(const nlohmann::json& j, const char* key, const T& fallback, const std::string& block) {
  if (!j.is_object() || !j.contains(key) || j[key].is_null()) return fallback;
  const nlohmann::json& v = j[key];
  const auto refuse = [&](const std::string& want) {
    return Error(fmt::format("{}.{} must be {} (got {}); re-run `clumpkit fit` to rewrite the file", block, key, want,
                             v.dump().substr(0, 40)));
  };
  if constexpr (std::is_same_v<T, bool>) {
    if (!v.is_boolean()) throw refuse("true or false");
  } else if constexpr (std::is_integral_v<T>) {
    const std::string range = fmt::format("a whole number from {} to {}", std::numeric_limits<T>::min(), std::numeric_limits<T>::max());
    if (!v.is_number_integer()) throw refuse(range);
    if (v.is_number_unsigned() ? v.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<T>::max())
                               : (v.get<std::int64_t>() < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
                                  (std::is_signed_v<T> && v.get<std::int64_t>() > static_cast<std::int64_t>(std::numeric_limits<T>::max()))))
      throw refuse(range);
  } else if constexpr (std::is_floating_point_v<T>) {
    if (!v.is_number() || !std::isfinite(v.get<double>())) throw refuse("a finite number");
  } else {
    if (!v.is_string()) throw refuse("a string");
  }
  return v.get<T>();
}

SourceMesh source_mesh_from_json(const nlohmann::json& j) {
  SourceMesh m;
  m.path = record_value<std::string>(j, "path", "", "source_mesh");
  m.hash_fnv1a64 = record_value<std::string>(j, "hash_fnv1a64", "", "source_mesh");
  m.file_units = record_value<std::string>(j, "file_units", "", "source_mesh");
  m.imported_from = record_value<std::string>(j, "imported_from", "", "source_mesh");
  m.format = record_value<std::string>(j, "format", "", "source_mesh");
  if (j.is_object() && j.contains("properties")) {
    const nlohmann::json& p = j["properties"];
    const std::string b = "source_mesh.properties";
    MeshProperties q;
    q.volume = record_value(p, "volume", 0.0, b);
    q.area = record_value(p, "area", 0.0, b);
    q.centroid = vector3_from_json(p.at("centroid"), b + ".centroid");
    q.inertia = matrix3_from_json(p.at("inertia_unit_density"), b + ".inertia_unit_density");
    q.principal.moments = vector3_from_json(p.at("principal_moments"), b + ".principal_moments");
    q.principal.axes = matrix3_from_json(p.at("principal_axes"), b + ".principal_axes").transpose();
    if (p.contains("dimensions")) {
      q.dimensions.length = record_value(p["dimensions"], "length", 0.0, b + ".dimensions");
      q.dimensions.width = record_value(p["dimensions"], "width", 0.0, b + ".dimensions");
      q.dimensions.thickness = record_value(p["dimensions"], "thickness", 0.0, b + ".dimensions");
    }
    q.equivalent_diameter = record_value(p, "equivalent_diameter", 0.0, b);
    q.sphericity = record_value(p, "sphericity", 0.0, b);
    m.properties = q;
  }
  return m;
}

std::optional<FitRecord> fit_from_json(const nlohmann::json& j) {
  if (!j.is_object() || j.empty()) return std::nullopt;
  FitRecord f;
  f.spheres = record_value(j, "spheres", 0, "fit");
  const nlohmann::json none = nlohmann::json::object();
  const nlohmann::json& s = j.contains("settings") ? j["settings"] : none;
  f.n = record_value<std::string>(s, "n", std::to_string(f.spheres), "fit.settings");
  f.target_precision = record_value(s, "target_precision", 0.0, "fit.settings");
  if (s.contains("target_reached") && !s["target_reached"].is_null())
    f.target_reached = record_value(s, "target_reached", false, "fit.settings");
  f.allow_components = record_value(s, "allow_components", false, "fit.settings");
  f.min_radius = record_value(s, "min_radius", 0.0, "fit.settings");
  f.radius = record_value(s, "radius", 0.0, "fit.settings");
  f.no_overlap = record_value(s, "no_overlap", false, "fit.settings");
  f.containment = record_value<std::string>(s, "containment", "inside", "fit.settings") == "free" ? Containment::free
                                                                                                  : Containment::inside;
  f.containment_tolerance = record_value(s, "containment_tolerance", 0.0, "fit.settings");
  f.waviness_weight = record_value(s, "waviness_weight", 0.0, "fit.settings");
  f.inertia_weight = record_value(s, "inertia_weight", 0.0, "fit.settings");
  f.seed = record_value<std::uint64_t>(s, "seed", 0, "fit.settings");
  f.volume_samples = record_value(s, "volume_samples", 0, "fit.settings");
  f.surface_samples = record_value(s, "surface_samples", 0, "fit.settings");
  f.algorithm = record_value<std::string>(j, "algorithm", "", "fit");
  if (j.contains("max_protrusion")) f.max_protrusion = record_value(j, "max_protrusion", 0.0, "fit");
  if (j.contains("centres_moved")) f.centres_moved = record_value(j, "centres_moved", 0, "fit");
  if (j.contains("reach")) f.reach = record_value(j, "reach", 1.0, "fit");
  const nlohmann::json& h = j.contains("history") ? j["history"] : none;
  f.evaluations = record_value(h, "evaluations", 0, "fit.history");
  f.final_objective = record_value(h, "final_objective", 0.0, "fit.history");
  f.seconds = record_value(h, "seconds", 0.0, "fit.history");
  const std::string start = record_value<std::string>(h, "start_kept", "", "fit.history");
  f.start_kept = 0;
  for (int k = 1; k <= 3; ++k)
    if (start == start_name(k)) f.start_kept = k;
  if (h.contains("stages") && h["stages"].is_array())
    for (const auto& st : h["stages"])
      f.stages.push_back({record_value(st, "eps", 0.0, "fit.history.stages"), record_value(st, "evaluations", 0, "fit.history.stages"),
                          record_value(st, "objective", 0.0, "fit.history.stages"), record_value(st, "seconds", 0.0, "fit.history.stages")});
  return f;
}

// A metric of the file within the range its definition allows (clump_metrics.hpp); a value
// outside it is a damaged or hand-made section, refused rather than shown ("dice -3").
double metric(const nlohmann::json& j, const char* key, double lo, double hi, const std::string& block = "metrics") {
  const double v = record_value(j, key, 0.0, block);
  if (!(v >= lo && v <= hi))
    throw Error(fmt::format("{}.{} is {:g}, outside the {:g} to {:g} its definition allows", block, key, v, lo, hi));
  return v;
}

ClumpMetrics metrics_from_json(const nlohmann::json& j) {
  constexpr double any = std::numeric_limits<double>::max();
  ClumpMetrics m;
  m.precision = metric(j, "precision", -any, 1);  // 1 - |C sym T| / |T|
  m.dice = metric(j, "dice", 0, 1);
  m.iou = metric(j, "iou", 0, 1);
  m.volume_ratio = metric(j, "volume_ratio", 0, any);
  m.inside_fraction = metric(j, "inside_fraction", 0, 1);
  m.coverage = metric(j, "coverage", 0, 1);
  m.inertia_ratio = vector3_from_json(j.at("inertia_ratio"), "metrics.inertia_ratio");
  m.inertia_ratio_mass_matched = vector3_from_json(j.at("inertia_ratio_mass_matched"), "metrics.inertia_ratio_mass_matched");
  if (!(m.inertia_ratio.minCoeff() >= 0 && m.inertia_ratio_mass_matched.minCoeff() >= 0))
    throw Error("metrics.inertia_ratio holds a negative ratio of moments of inertia");
  m.com_offset = metric(j, "com_offset", 0, any);
  m.surface_deviation_rms = metric(j, "surface_deviation_rms", 0, any);
  m.surface_deviation_max = metric(j, "surface_deviation_max", 0, any);
  m.max_protrusion = j.contains("max_protrusion") && !j["max_protrusion"].is_null() ? metric(j, "max_protrusion", -any, any)
                                                                                    : std::nan("");  // older files: not recorded
  m.sphere_groups = record_value(j, "sphere_groups", 0, "metrics");  // 0: a file of a clumpkit before the key
  if (j.contains("sphere_groups") && m.sphere_groups < 1)
    throw Error(fmt::format("metrics.sphere_groups is {}, and a clump has at least 1", m.sphere_groups));
  m.area_ratio = metric(j, "area_ratio", 0, any);
  m.min_radius = metric(j, "min_radius", 0, any);
  m.line_spacing = metric(j, "line_spacing", 0, any);
  if (j.contains("sphericity")) {
    m.sphericity_clump = metric(j["sphericity"], "clump", 0, 1, "metrics.sphericity");
    m.sphericity_mesh = metric(j["sphericity"], "mesh", 0, 1, "metrics.sphericity");
  }
  return m;
}

// The file's format and version: a clumpkit clump file no newer than this clumpkit reads.
void check_format(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object() || j.value("format", "") != "clumpkit-clump")
    throw Error(where + " is not a clumpkit clump file (no \"format\": \"clumpkit-clump\"); to bring in another "
                        "tool's clump use `clumpkit import`");
  if (!j.contains("version") || !j["version"].is_number_integer())
    throw Error(where + " has no integer \"version\"");
  const std::int64_t version = j["version"].is_number_unsigned() && j["version"].get<std::uint64_t>() > INT64_MAX
                                   ? INT64_MAX
                                   : j["version"].get<std::int64_t>();  // not get<int>: 4294967297 read as 1
  if (version > clump_file_version)
    throw Error(fmt::format("{} is clump file version {}, newer than this clumpkit reads ({}); upgrade clumpkit",
                            where, version, clump_file_version));
  if (version < 1) throw Error(fmt::format("{} has an invalid version {}", where, version));
}

// The body-frame spheres [x, y, z, r]: finite, with positive radii.
std::vector<Sphere> spheres_from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.contains("spheres") || !j["spheres"].is_array() || j["spheres"].empty())
    throw Error(where + ": \"spheres\" must be a non-empty list of [x, y, z, r]");
  std::vector<Sphere> body;
  for (std::size_t i = 0; i < j["spheres"].size(); ++i) {
    const auto& s = j["spheres"][i];
    if (!s.is_array() || s.size() != 4)
      throw Error(fmt::format("{}: sphere {} is not a list [x, y, z, r]", where, i));
    double v[4];
    for (int k = 0; k < 4; ++k) {
      if (!s[k].is_number()) throw Error(fmt::format("{}: sphere {} has a value that is not a number", where, i));
      v[k] = s[k].get<double>();
      if (!std::isfinite(v[k])) throw Error(fmt::format("{}: sphere {} has a non-finite value", where, i));
    }
    if (!(v[3] > 0)) throw Error(fmt::format("{}: sphere {} has radius {} (must be positive)", where, i, v[3]));
    body.push_back({{v[0], v[1], v[2]}, v[3]});
  }
  return body;
}

// The clump of the spheres as written, and body_from_mesh after it. The union is recomputed from
// the body-frame spheres: a file in its canonical frame keeps its numbers bit for bit
// (canonical_clump leaves such spheres where they are), a hand-edited one is re-framed, and
// body_from_mesh follows: x' = Rc (R x_mesh + t) + tc.
Clump framed_clump(const nlohmann::json& j, const std::vector<Sphere>& body, const std::string& where) {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  if (j.contains("body_from_mesh")) {
    R = matrix3_from_json(j["body_from_mesh"].at("rotation"), where + " body_from_mesh.rotation");
    t = vector3_from_json(j["body_from_mesh"].at("translation"), where + " body_from_mesh.translation");
    if ((R * R.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0)
      throw Error(where + ": body_from_mesh.rotation is not a rotation matrix");
  }
  Clump clump = canonical_clump(body);
  clump.translation = clump.rotation * t + clump.translation;
  clump.rotation = clump.rotation * R;
  return clump;
}

// A section of the wrong kind is a damaged file, not one to read around.
void check_sections(const nlohmann::json& j, const std::string& where) {
  for (const char* key : {"mass_properties", "metrics", "time_step", "body_from_mesh", "source_mesh", "fit"})
    if (j.contains(key) && !j[key].is_object())
      throw Error(fmt::format("{}: \"{}\" must be an object (a {{...}} section), not {}", where, key, j[key].type_name()));
  if (j.contains("notes") && (!j["notes"].is_array() || !std::all_of(j["notes"].begin(), j["notes"].end(), [](const auto& n) { return n.is_string(); })))
    throw Error(fmt::format("{}: \"notes\" must be a list of strings", where));
}

// A number the file must hold, bounded by its kind (clumpkit/bounds.hpp).
double bounded_number(const nlohmann::json& v, const Bound& b, const std::string& key, const std::string& where) {
  if (!v.is_number()) throw Error(fmt::format("{}: {} must be a number", where, key));
  return checked(v.get<double>(), b, where + ": " + key);
}

// The metrics section, within its ranges. Metrics of other spheres (edited after the fit) are
// dropped; metrics with no stamp (a file of a clumpkit before the stamp, or made by hand) are
// kept, and both said.
void read_metrics(const nlohmann::json& j, const std::string& where, ClumpDocument& doc) {
  if (!j.contains("metrics") || !j["metrics"].is_object()) return;
  try {
    doc.metrics = metrics_from_json(j["metrics"]);
  } catch (const nlohmann::json::exception&) {
    throw Error(where + ": the \"metrics\" section is malformed; recompute it with `clumpkit info FILE --against MESH`");
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}; recompute the metrics with `clumpkit info FILE --against MESH`", where, e.what()));
  }
  const auto& stamp = j["metrics"];
  if (!stamp.contains("spheres_hash")) {
    doc.notes.push_back(unstamped_metrics_note);
  } else if (stamp["spheres_hash"] != spheres_hash(j["spheres"])) {
    doc.metrics.reset();
    doc.notes.push_back(stale_metrics_note);
  }
}

ClumpDocument document_from_json(const nlohmann::json& j, const std::string& where) {
  check_format(j, where);
  const std::vector<Sphere> body = spheres_from_json(j, where);
  ClumpDocument doc;
  doc.clump = framed_clump(j, body, where);
  check_sections(j, where);
  double density = 1000;
  if (j.contains("mass_properties") && j["mass_properties"].contains("density"))
    density = bounded_number(j["mass_properties"]["density"], density_bound, "mass_properties.density", where);
  doc.clump.density = density;
  if (j.contains("particle_mass") && !j["particle_mass"].is_null())
    doc.particle_mass = bounded_number(j["particle_mass"], particle_mass_bound, "particle_mass", where);
  read_metrics(j, where, doc);
  if (j.contains("time_step") && j["time_step"].contains("material")) {
    const auto& m = j["time_step"]["material"];
    if (m.contains("shear_modulus"))
      doc.material.shear_modulus = bounded_number(m["shear_modulus"], shear_modulus_bound, "time_step.material.shear_modulus", where);
    if (m.contains("poisson_ratio"))
      doc.material.poisson_ratio = bounded_number(m["poisson_ratio"], poisson_ratio_bound, "time_step.material.poisson_ratio", where);
  }
  if (j.contains("notes") && j["notes"].is_array())
    for (const auto& n : j["notes"])
      if (n.is_string()) doc.notes.push_back(n.get<std::string>());
  add_layout_notes(doc);  // said once, whether the file says it or not
  if (j.contains("source_mesh")) doc.source_mesh = source_mesh_from_json(j["source_mesh"]);
  if (j.contains("fit")) doc.fit = fit_from_json(j["fit"]);
  return doc;
}

}  // namespace

ClumpDocument read_clump_file(const std::filesystem::path& path) {
  constexpr std::uintmax_t max_bytes = 256u << 20;  // 1000 spheres take ~100 kB
  const std::string text = read_input_file(path, max_bytes, "clump file");
  if (const auto nul = text.find('\0'); nul != std::string::npos)
    throw Error(fmt::format("'{}' holds a NUL byte at offset {}: not a clump file (JSON text); re-run `clumpkit fit` to rewrite it",
                            path.string(), nul));
  nlohmann::json j;
  try {
    // A key twice in one object: nlohmann keeps the last, so a hand edit could be half ignored.
    std::vector<std::set<std::string>> keys;  // of each object open
    j = nlohmann::json::parse(text, [&](int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
      using E = nlohmann::json::parse_event_t;
      if (event == E::object_start) keys.emplace_back();
      else if (event == E::object_end && !keys.empty()) keys.pop_back();
      else if (event == E::key && !keys.empty() && !keys.back().insert(parsed.get<std::string>()).second)
        throw Error(fmt::format("'{}' names the key \"{}\" twice in one object; keep one of them", path.string(),
                                parsed.get<std::string>()));
      return true;
    });
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(fmt::format("'{}' is not valid JSON ({}); is it truncated? Re-run `clumpkit fit` to rewrite it",
                            path.string(), e.what()));
  } catch (const nlohmann::json::exception& e) {  // e.g. a number beyond double range (1e400)
    throw Error(fmt::format("'{}' cannot be read as JSON: {}; fix the value it names", path.string(), e.what()));
  }
  const std::string where = fmt::format("'{}'", path.string());
  try {
    return document_from_json(j, where);
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: {}; the file does not follow the clumpkit-clump format (docs/clump-file.md)", where,
                            e.what()));
  }
}

std::string file_hash(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::uint64_t h = fnv1a_basis;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    h = fnv1a({buf, static_cast<std::size_t>(in.gcount())}, h);
    if (!in) break;
  }
  return hex(h);
}

}  // namespace clumpkit::shape
