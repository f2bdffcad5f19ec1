// Generic files: CSV (x,y,z,r), VTK XML PolyData for ParaView, and an STL of the union surface.
#include "../cgal_mesh.hpp"
#include "../disjoint_sets.hpp"
#include "clumpkit/shape/mesh_io.hpp"
#include "export_common.hpp"

#include <CGAL/alpha_wrap_3.h>

#include <algorithm>
#include <map>
#include <cmath>
#include <numbers>

namespace clumpkit::shape::exporter {

ExportResult csv(const Scaled& c) {
  ExportResult r;
  std::string t = header(c, "#", "not in this file");
  t += "x,y,z,r\n" + sphere_rows(c, ",");
  r.files = {{c.name + ".csv", t}};
  return r;
}

ExportResult vtp(const Scaled& c) {
  // One vertex per sphere with radius, clump_id, sphere_id; the principal axes and moments as
  // field data. In ParaView: Glyph > Sphere, Scale Array radius, Scale Factor 2 (vtkSphereSource
  // has radius 0.5).
  const auto list = [&](auto f) {
    std::string s;
    for (std::size_t i = 0; i < c.count(); ++i) s += f(i) + " ";
    return s;
  };
  std::string t = "<?xml version=\"1.0\"?>\n<!--\n" + header(c, " ", "field data principal_moments (kg m^2)") +
                  " In ParaView: Glyph > Sphere, Scale Array radius, Scale Factor 2.\n-->\n";
  t += "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n<FieldData>\n";
  t += "<DataArray type=\"Float64\" Name=\"principal_axes\" NumberOfComponents=\"3\" NumberOfTuples=\"3\" "
       "format=\"ascii\">1 0 0 0 1 0 0 0 1</DataArray>\n";
  t += fmt::format("<DataArray type=\"Float64\" Name=\"principal_moments\" NumberOfTuples=\"3\" format=\"ascii\">{} {} "
                   "{}</DataArray>\n",
                   num(c.moments[0]), num(c.moments[1]), num(c.moments[2]));
  t += fmt::format("<DataArray type=\"Float64\" Name=\"mass\" NumberOfTuples=\"1\" format=\"ascii\">{}</DataArray>\n",
                   num(c.mass));
  t += fmt::format("</FieldData>\n<Piece NumberOfPoints=\"{0}\" NumberOfVerts=\"{0}\">\n<PointData Scalars=\"radius\">\n",
                   c.count());
  t += "<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">" +
       list([&](std::size_t i) { return num(c.spheres[i].radius); }) + "</DataArray>\n";
  t += "<DataArray type=\"Int32\" Name=\"clump_id\" format=\"ascii\">" + list([](std::size_t) { return std::string("0"); }) +
       "</DataArray>\n";
  t += "<DataArray type=\"Int32\" Name=\"sphere_id\" format=\"ascii\">" +
       list([](std::size_t i) { return std::to_string(i); }) + "</DataArray>\n</PointData>\n";
  t += "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">" + list([&](std::size_t i) {
         const auto& p = c.spheres[i].centre;
         return num(p.x()) + " " + num(p.y()) + " " + num(p.z());
       }) +
       "</DataArray>\n</Points>\n";
  t += "<Verts>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">" +
       list([](std::size_t i) { return std::to_string(i); }) + "</DataArray>\n";
  t += "<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">" +
       list([](std::size_t i) { return std::to_string(i + 1); }) + "</DataArray>\n</Verts>\n";
  t += "</Piece>\n</PolyData>\n</VTKFile>\n";
  ExportResult r;
  r.files = {{c.name + ".vtp", t}};
  return r;
}

namespace {

// The outward shell of largest volume: wrapping a point sample of a closed surface also makes
// an inner, inward-facing shell, which this drops.
Mesh outer_shell(const Mesh& m) {
  DisjointSets sets(m.vertices.size());
  for (const auto& f : m.faces) sets.join(f[0], f[1]), sets.join(f[1], f[2]);
  const auto root = [&](int v) { return sets.find(v); };
  std::map<int, double> volume;
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    volume[root(m.faces[f][0])] += m.corner(f, 0).dot(m.corner(f, 1).cross(m.corner(f, 2))) / 6;
  int best = -1;
  for (const auto& [r, v] : volume)
    if (best < 0 || v > volume[best]) best = r;
  Mesh out;
  std::vector<int> index(m.vertices.size(), -1);
  for (const auto& f : m.faces) {
    if (root(f[0]) != best) continue;
    std::array<int, 3> g{};
    for (int k = 0; k < 3; ++k) {
      if (index[f[k]] < 0) index[f[k]] = static_cast<int>(out.vertices.size()), out.vertices.push_back(m.vertices[f[k]]);
      g[k] = index[f[k]];
    }
    out.faces.push_back(g);
  }
  return out;
}

}  // namespace

ExportResult stl(const Scaled& c) {
  // The union's surface: points on every sphere that no other sphere covers (Fibonacci
  // lattice, about 2000 per sphere), wrapped by CGAL's alpha wrap (watertight, manifold).
  // The resolution follows the smallest sphere, but not below a third of the largest: a far smaller
  // sphere would ask for (r_max / r_min)^2 times the points (a 1e-6 m sphere beside 1e-3 m ones
  // took 1.6 GB); such spheres are drawn at that resolution, and the export says so.
  std::vector<cgal::Point> points;
  double r_min = 1e300, r_max = 0;
  for (const auto& s : c.spheres) r_min = std::min(r_min, s.radius), r_max = std::max(r_max, s.radius);
  const double r_ref = std::max(r_min, r_max / 3);
  ExportResult r;
  if (r_ref > r_min)
    r.warnings.push_back(fmt::format("stl: spheres smaller than a third of the largest ({:g} m) are drawn at that "
                                     "resolution: the surface is smoother than the union there",
                                     r_ref));
  for (const auto& s : c.spheres) {
    const int n = std::max(200, static_cast<int>(2000 * (s.radius / r_ref) * (s.radius / r_ref)));
    for (int k = 0; k < n; ++k) {
      const double z = 1 - (2.0 * k + 1) / n, rho = std::sqrt(1 - z * z);
      const double phi = k * std::numbers::pi * (3 - std::sqrt(5.0));  // golden angle
      const Eigen::Vector3d p = s.centre + s.radius * Eigen::Vector3d(rho * std::cos(phi), rho * std::sin(phi), z);
      bool covered = false;
      for (const auto& o : c.spheres)
        if (&o != &s && (p - o.centre).norm() < o.radius * (1 - 1e-9)) {
          covered = true;
          break;
        }
      if (!covered) points.emplace_back(p.x(), p.y(), p.z());
    }
  }
  cgal::SurfaceMesh wrap;
  CGAL::alpha_wrap_3(points, 0.15 * r_ref, 0.005 * r_ref, wrap);
  Mesh mesh = outer_shell(cgal::from_surface_mesh(wrap));
  if (c.surface_in_mesh_frame)  // x_mesh = R^T (x_body - t)
    for (auto& v : mesh.vertices) v = c.body_from_mesh_rotation.transpose() * (v - c.body_from_mesh_translation);
  std::string bytes = encode_mesh(mesh, ".stl", c.surface_unit);
  // The binary header names the units; say what the surface is, in its 80 characters.
  const std::string label = fmt::format("clumpkit union of {} spheres, units: {}, {} frame", c.count(), to_string(c.surface_unit),
                                        c.surface_in_mesh_frame ? "mesh" : "body");
  std::copy(label.begin(), label.begin() + std::min<std::size_t>(label.size(), 80), bytes.begin());
  r.files = {{c.name + "_union.stl", bytes}};
  return r;
}

}  // namespace clumpkit::shape::exporter
