// Final states of any engine for the read-out: clumpkit VTP frames and LIGGGHTS/LAMMPS dumps.
#include "clumpkit/dem/piling/piling_readout.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/input_file.hpp"
#include "clumpkit/shape/sphere_union.hpp"
#include "engine/vtk_xml_read.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>

namespace clumpkit::dem {
namespace {

constexpr std::uintmax_t max_state_bytes = std::uintmax_t{4} << 30;  // 4 GiB: larger is not a pile's final state

// A body id: a whole number a double holds exactly (a larger one, or 1e300, cannot be cast).
long body_id(double v, const std::filesystem::path& p) {
  if (!(std::abs(v) <= 9007199254740992.0 && v == std::floor(v)))
    throw Error(fmt::format("'{}': body id {:g} is not a whole number within +-2^53", p.string(), v));
  return static_cast<long>(v);
}

// A clumpkit frame, or any VTK XML PolyData or UnstructuredGrid with its arrays (re-saved by
// ParaView or VTK in any data mode): Points, radius and body_id, optionally velocity.
std::vector<SeedSphere> read_vtp(const std::string& text, const std::filesystem::path& p) {
  const VtkPointArrays a = read_vtk_xml_points(text, {"radius", "body_id", "velocity"}, p);
  for (const char* name : {"radius", "body_id"})
    if (!a.point_data.count(name))
      throw Error(fmt::format("'{}' has no {} point array; a clumpkit frame has Points, radius, body_id and velocity", p.string(), name));
  for (const auto& [name, components] : a.components)
    if (components != (name == "velocity" ? 3 : 1))
      throw Error(fmt::format("'{}': the {} array has {} components, not {}", p.string(), name, components, name == "velocity" ? 3 : 1));
  const std::vector<double>&radius = a.point_data.at("radius"), &body = a.point_data.at("body_id");
  const auto v = a.point_data.find("velocity");
  std::vector<SeedSphere> out(a.points);
  for (std::size_t i = 0; i < a.points; ++i) {
    out[i].xyzr = {a.xyz[3 * i], a.xyz[3 * i + 1], a.xyz[3 * i + 2], radius[i]};
    out[i].body = body_id(body[i], p);
    if (v != a.point_data.end()) out[i].speed = Eigen::Vector3d(v->second[3 * i], v->second[3 * i + 1], v->second[3 * i + 2]).norm();
  }
  return out;
}

std::vector<SeedSphere> read_dump(const std::string& text, const std::filesystem::path& p) {
  std::stringstream in(text);
  std::vector<SeedSphere> out;
  std::map<std::string, int> col;
  bool atoms = false;
  long line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line.rfind("ITEM:", 0) == 0) {
      if (line.rfind("ITEM: TIMESTEP", 0) == 0) out.clear();  // keep the last snapshot
      atoms = line.rfind("ITEM: ATOMS", 0) == 0;
      if (atoms) {
        col.clear();
        std::stringstream h(line.substr(11));
        int k = 0;
        for (std::string name; h >> name; ++k)
          if (!col.emplace(name, k).second)  // found by fuzzing: a repeated name left a column past the row's end
            throw Error(fmt::format("'{}' line {}: the ATOMS header names column '{}' twice", p.string(), line_no, name));
        for (const char* need : {"x", "y", "z", "radius"})
          if (!col.count(need))
            throw Error(fmt::format("'{}' line {}: the dump has no '{}' column; dump at least id mol x y z radius (and vx vy vz)",
                                    p.string(), line_no, need));
      }
      continue;
    }
    if (!atoms) continue;
    std::stringstream ss(line);
    std::vector<double> v;
    for (double x; ss >> x;) v.push_back(x);
    if (v.empty()) continue;
    if (v.size() < col.size() || !std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); }))
      throw Error(fmt::format("'{}' line {}: {} numbers for {} columns, or a non-finite one (a truncated dump?)", p.string(), line_no,
                              v.size(), col.size()));
    SeedSphere s;
    s.xyzr = {v[col["x"]], v[col["y"]], v[col["z"]], v[col["radius"]]};
    long body = out.size();  // no body column: each sphere its own seed
    for (const char* name : {"mol", "id_multisphere", "body", "clump"})
      if (col.count(name)) {
        body = body_id(v[col[name]], p);
        break;
      }
    s.body = body;
    if (col.count("vx") && col.count("vy") && col.count("vz")) s.speed = Eigen::Vector3d(v[col["vx"]], v[col["vy"]], v[col["vz"]]).norm();
    out.push_back(s);
  }
  if (col.empty()) throw Error(fmt::format("'{}' has no 'ITEM: ATOMS' section; give a LIGGGHTS/LAMMPS text dump or a clumpkit .vtp frame", p.string()));
  return out;
}

}  // namespace

std::vector<SeedSphere> read_final_state(const std::filesystem::path& path) {
  const std::string text = read_input_file(path, max_state_bytes, "final state (VTP frame or dump)");
  std::vector<SeedSphere> s;
  if (text.find("<VTKFile") != std::string::npos) s = read_vtp(text, path);
  else if (text.find("ITEM:") != std::string::npos) s = read_dump(text, path);
  else throw Error(fmt::format("'{}' is neither a VTP frame nor a LIGGGHTS/LAMMPS dump", path.string()));
  if (s.empty()) throw Error(fmt::format("'{}' holds no spheres", path.string()));
  for (const auto& q : s)
    if (!(q.xyzr[3] > 0)) throw Error(fmt::format("'{}': a sphere of radius {:g}; radii must be positive", path.string(), q.xyzr[3]));
  return s;
}

double state_equivalent_diameter(const std::vector<SeedSphere>& state) {
  std::map<long, std::vector<shape::Sphere>> seeds;
  for (const auto& s : state) seeds[s.body].push_back({s.xyzr.head<3>(), s.xyzr[3]});
  if (seeds.empty()) throw Error("no seeds in the state");
  std::vector<double> volumes;
  const std::size_t step = std::max<std::size_t>(1, seeds.size() / 25);
  std::size_t k = 0;
  for (const auto& [id, spheres] : seeds)
    if (k++ % step == 0 && volumes.size() < 25) volumes.push_back(shape::union_properties(spheres).volume);
  std::nth_element(volumes.begin(), volumes.begin() + volumes.size() / 2, volumes.end());
  return std::cbrt(6 * volumes[volumes.size() / 2] / std::numbers::pi);  // d = (6 V / pi)^(1/3)
}

}  // namespace clumpkit::dem
