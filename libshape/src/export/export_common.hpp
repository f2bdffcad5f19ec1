#pragma once
// What every exporter needs: the clump scaled and at its final density, in the body frame.
#include "clumpkit/shape/clump_export.hpp"

#include <fmt/format.h>

#include <string>

namespace clumpkit::shape::exporter {

struct Scaled {
  std::vector<Sphere> spheres;  // body frame (COM at origin, principal axes), m
  double volume = 0;            // of the union, m^3
  double density = 0;           // kg/m^3
  double mass = 0;              // kg
  Eigen::Matrix3d inertia;      // kg m^2 about the COM, body axes (diagonal)
  Eigen::Vector3d moments;      // principal, ascending, kg m^2
  double equivalent_diameter = 0;  // (6V/pi)^(1/3), m
  std::string name;
  int template_index = 1;
  Eigen::Matrix3d body_from_mesh_rotation = Eigen::Matrix3d::Identity();  // x_body = R x_mesh + t
  Eigen::Vector3d body_from_mesh_translation = Eigen::Vector3d::Zero();
  LengthUnit surface_unit = LengthUnit::m;  // of the union surface (stl)
  bool surface_in_mesh_frame = false;
  std::size_t count() const { return spheres.size(); }
};

Scaled scaled_clump(const ClumpDocument& doc, const ExportOptions& options);

// The header every snippet carries: units, frame, tensor order, quaternion convention.
std::string header(const Scaled& c, const std::string& comment, const std::string& tensor_order,
                   const std::string& extra = "");

// Round-trip formatting of a double.
inline std::string num(double x) { return fmt::format("{:.17g}", x); }



// One line per sphere: x, y, z, r (m, round-trip precision) joined by `sep`, then `suffix`.
inline std::string sphere_rows(const Scaled& c, const std::string& sep, const std::string& suffix = "") {
  std::string rows;
  for (const auto& s : c.spheres)
    rows += num(s.centre.x()) + sep + num(s.centre.y()) + sep + num(s.centre.z()) + sep + num(s.radius) + suffix + "\n";
  return rows;
}

ExportResult liggghts(const Scaled& c);
ExportResult lammps(const Scaled& c);
ExportResult yade(const Scaled& c);
ExportResult edem(const Scaled& c);
ExportResult pfc(const Scaled& c);
ExportResult mercurydpm(const Scaled& c);
ExportResult chrono(const Scaled& c);
ExportResult demengine(const Scaled& c);
ExportResult kratos(const Scaled& c);
ExportResult csv(const Scaled& c);
ExportResult vtp(const Scaled& c);
ExportResult stl(const Scaled& c);

}  // namespace clumpkit::shape::exporter
