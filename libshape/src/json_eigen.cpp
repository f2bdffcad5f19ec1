#include "json_eigen.hpp"

#include "clumpkit/shape/mesh_report.hpp"

#include "clumpkit/error.hpp"

#include <cmath>

namespace clumpkit::shape {
namespace {

double finite_number(const nlohmann::json& j, const std::string& what) {
  if (!j.is_number()) throw Error(what + ": expected a number, got " + j.dump());
  const double x = j.get<double>();
  if (!std::isfinite(x)) throw Error(what + ": the value is not finite");
  return x;
}

}  // namespace

Eigen::Vector3d vector3_from_json(const nlohmann::json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 3) throw Error(what + ": expected a list of 3 numbers");
  return {finite_number(j[0], what), finite_number(j[1], what), finite_number(j[2], what)};
}

Eigen::Matrix3d matrix3_from_json(const nlohmann::json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 3) throw Error(what + ": expected a 3x3 matrix (3 rows of 3 numbers)");
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r) m.row(r) = vector3_from_json(j[r], what).transpose();
  return m;
}

nlohmann::json to_json(const MeshProperties& p) {
  return {{"volume", p.volume},
          {"area", p.area},
          {"centroid", to_json(p.centroid)},
          {"inertia_unit_density", to_json(p.inertia)},
          {"principal_moments", to_json(p.principal.moments)},
          {"principal_axes", to_json(Eigen::Matrix3d(p.principal.axes.transpose()))},
          {"dimensions", {{"length", p.dimensions.length}, {"width", p.dimensions.width},
                          {"thickness", p.dimensions.thickness}}},
          {"equivalent_diameter", p.equivalent_diameter},
          {"sphericity", p.sphericity}};
}

nlohmann::json to_json(const MeshHealth& h) {
  return {{"vertices", h.vertices},
          {"faces", h.faces},
          {"watertight", h.watertight()},
          {"manifold", h.manifold()},
          {"consistently_oriented", h.consistently_oriented()},
          {"inverted", h.inverted()},
          {"border_edges", h.border_edges},
          {"non_manifold_edges", h.non_manifold_edges},
          {"misoriented_edges", h.misoriented_edges},
          {"degenerate_faces", h.degenerate_faces},
          {"self_intersection_checked", h.self_intersection_checked},
          {"self_intersecting_pairs", h.self_intersecting_pairs},
          {"components", h.components},
          {"closed_solid", h.closed_solid()}};
}

std::string mesh_info_json(const MeshProperties& p, const MeshHealth& h, const std::string& file,
                           const std::string& file_units, bool open) {
  nlohmann::json j = to_json(p);
  j["units"] = "SI (m, m^2, m^3; inertia in kg m^2 at density 1 kg/m^3)";
  j["file"] = file;
  j["file_units"] = file_units;
  j["health"] = to_json(h);
  j["watertight"] = h.watertight();
  if (open) j["volume_note"] = "open mesh: volume, centroid and inertia with its border closed by a fan to its centroid";
  return j.dump(2) + "\n";
}

}  // namespace clumpkit::shape
