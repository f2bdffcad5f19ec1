#include "clumpkit/dem/engine/output.hpp"

#include "clumpkit/atomic_file.hpp"
#include "clumpkit/dem/engine/neighbour_list.hpp"
#include "clumpkit/dem/engine/step.hpp"
#include "clumpkit/dem/engine/world_measures.hpp"

#include <fmt/format.h>

namespace clumpkit::dem {

std::string spheres_vtp(const World& w) {
  std::string pts, rad, body, vel, conn, off;
  for (std::size_t i = 0; i < w.spheres.size(); ++i) {
    const Sphere& s = w.spheres[i];
    const Body& b = w.bodies[s.body];
    const Eigen::Vector3d p = b.x + b.q * s.offset, v = b.v + b.omega().cross(b.q * s.offset);
    pts += fmt::format("{:.9g} {:.9g} {:.9g} ", p.x(), p.y(), p.z());
    vel += fmt::format("{:.6g} {:.6g} {:.6g} ", v.x(), v.y(), v.z());
    rad += fmt::format("{:.9g} ", s.radius);
    body += fmt::format("{} ", s.body);
    conn += fmt::format("{} ", i);
    off += fmt::format("{} ", i + 1);
  }
  return fmt::format(
      "<?xml version=\"1.0\"?>\n<!-- clumpkit DEM frame, time {0:.9g} s, units SI (m, m/s); ParaView: Glyph > Sphere, "
      "Scale Array radius, Scale Factor 2 -->\n"
      "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n"
      "<Piece NumberOfPoints=\"{1}\" NumberOfVerts=\"{1}\">\n<PointData Scalars=\"radius\">\n"
      "<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">{2}</DataArray>\n"
      "<DataArray type=\"Int32\" Name=\"body_id\" format=\"ascii\">{3}</DataArray>\n"
      "<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">{4}</DataArray>\n"
      "</PointData>\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">{5}</DataArray>\n"
      "</Points>\n<Verts>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">{6}</DataArray>\n"
      "<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">{7}</DataArray>\n</Verts>\n</Piece>\n</PolyData>\n"
      "</VTKFile>\n",
      w.time, w.spheres.size(), rad, body, vel, pts, conn, off);
}

FrameSeries::FrameSeries(std::filesystem::path dir, std::string prefix, std::vector<double> times)
    : dir_(std::move(dir)), prefix_(std::move(prefix)), times_(std::move(times)) {}

std::string walls_vtp(const World& w) {
  std::string pts, conn, off;
  std::size_t base = 0, polys = 0;
  for (const auto& m : w.meshes) {
    for (const auto& v : m.vertices) pts += fmt::format("{:.9g} {:.9g} {:.9g} ", v.x(), v.y(), v.z());
    for (const auto& t : m.triangles) {
      conn += fmt::format("{} {} {} ", base + t[0], base + t[1], base + t[2]);
      off += fmt::format("{} ", 3 * ++polys);
    }
    base += m.vertices.size();
  }
  return fmt::format(
      "<?xml version=\"1.0\"?>\n<!-- clumpkit DEM mesh walls, time {0:.9g} s, units m -->\n"
      "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n"
      "<Piece NumberOfPoints=\"{1}\" NumberOfPolys=\"{2}\">\n<Points>\n"
      "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">{3}</DataArray>\n</Points>\n<Polys>\n"
      "<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">{4}</DataArray>\n"
      "<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">{5}</DataArray>\n</Polys>\n</Piece>\n"
      "</PolyData>\n</VTKFile>\n",
      w.time, base, polys, pts, conn, off);
}

void FrameSeries::write(const World& w) {
  const std::string name = fmt::format("{}_{:05d}.vtp", prefix_, times_.size());
  write_file_atomically(dir_ / name, spheres_vtp(w));
  if (!w.meshes.empty())
    write_file_atomically(dir_ / fmt::format("{}_walls_{:05d}.vtp", prefix_, times_.size()), walls_vtp(w));
  times_.push_back(w.time);
  std::string pvd = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (std::size_t k = 0; k < times_.size(); ++k)
    pvd += fmt::format("<DataSet timestep=\"{:.9g}\" file=\"{}_{:05d}.vtp\"/>\n", times_[k], prefix_, k);
  pvd += "</Collection>\n</VTKFile>\n";
  write_file_atomically(dir_ / (prefix_ + ".pvd"), pvd);
}

std::string time_series_header(const World& w) {
  std::string h = "time_s,kinetic_energy_J,contacts,max_overlap_over_radius";
  for (std::size_t k = 0; k < w.planes.size(); ++k) h += fmt::format(",wall{0}_fx_N,wall{0}_fy_N,wall{0}_fz_N", k);
  for (std::size_t k = 0; k < w.meshes.size(); ++k) h += fmt::format(",mesh{0}_fx_N,mesh{0}_fy_N,mesh{0}_fz_N", k);
  return h + "\n";
}

std::string time_series_row(const World& w) {
  std::string r = fmt::format("{:.9g},{:.9g},{},{:.6g}", w.time, kinetic_energy(w), contact_count(w), w.max_overlap_ratio);
  const WallReactions walls = wall_reactions(w);
  for (const auto& f : walls.planes) r += fmt::format(",{:.6g},{:.6g},{:.6g}", f.x(), f.y(), f.z());
  for (const auto& f : walls.meshes) r += fmt::format(",{:.6g},{:.6g},{:.6g}", f.x(), f.y(), f.z());
  return r + "\n";
}

}  // namespace clumpkit::dem
