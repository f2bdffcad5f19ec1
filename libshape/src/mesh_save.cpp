// Mesh output: binary or ASCII STL, OBJ, PLY, OFF, each stating its length unit.
#include "clumpkit/atomic_file.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/mesh_io.hpp"

#include <fmt/format.h>

#include <cstring>
#include <string>

namespace clumpkit::shape {
namespace {

Eigen::Vector3d unit_normal(const Mesh& m, std::size_t f) {
  return (m.corner(f, 1) - m.corner(f, 0)).cross(m.corner(f, 2) - m.corner(f, 0)).normalized();
}

void put_float(std::string& out, float x) {
  char b[4];
  std::memcpy(b, &x, 4);
  out.append(b, 4);
}

std::string binary_stl(const Mesh& m, double k, const std::string& unit) {
  std::string header = fmt::format("clumpkit mesh, units: {}", unit);
  header.resize(80, ' ');
  std::string out = header;
  const auto n = static_cast<std::uint32_t>(m.faces.size());
  char nb[4];
  std::memcpy(nb, &n, 4);
  out.append(nb, 4);
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const Eigen::Vector3d nrm = unit_normal(m, f);
    for (int i = 0; i < 3; ++i) put_float(out, static_cast<float>(nrm[i]));
    for (int c = 0; c < 3; ++c)
      for (int i = 0; i < 3; ++i) put_float(out, static_cast<float>(m.corner(f, c)[i] * k));
    out.append(2, '\0');
  }
  return out;
}

std::string ascii_stl(const Mesh& m, double k, const std::string& unit) {
  std::string out = fmt::format("solid clumpkit_units_{}\n", unit);
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const Eigen::Vector3d nrm = unit_normal(m, f);
    out += fmt::format("facet normal {:.9g} {:.9g} {:.9g}\nouter loop\n", nrm.x(), nrm.y(), nrm.z());
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d p = m.corner(f, c) * k;
      out += fmt::format("vertex {:.17g} {:.17g} {:.17g}\n", p.x(), p.y(), p.z());
    }
    out += "endloop\nendfacet\n";
  }
  out += fmt::format("endsolid clumpkit_units_{}\n", unit);
  return out;
}

std::string obj(const Mesh& m, double k, const std::string& unit) {
  std::string out = fmt::format("# clumpkit mesh, units: {}\n", unit);
  for (const auto& v : m.vertices) out += fmt::format("v {:.17g} {:.17g} {:.17g}\n", v.x() * k, v.y() * k, v.z() * k);
  for (const auto& f : m.faces) out += fmt::format("f {} {} {}\n", f[0] + 1, f[1] + 1, f[2] + 1);
  return out;
}

std::string ply(const Mesh& m, double k, const std::string& unit) {
  std::string out = fmt::format(
      "ply\nformat ascii 1.0\ncomment clumpkit mesh, units: {}\nelement vertex {}\nproperty double x\n"
      "property double y\nproperty double z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
      unit, m.vertices.size(), m.faces.size());
  for (const auto& v : m.vertices) out += fmt::format("{:.17g} {:.17g} {:.17g}\n", v.x() * k, v.y() * k, v.z() * k);
  for (const auto& f : m.faces) out += fmt::format("3 {} {} {}\n", f[0], f[1], f[2]);
  return out;
}

std::string off(const Mesh& m, double k, const std::string& unit) {
  std::string out = fmt::format("OFF\n# clumpkit mesh, units: {}\n{} {} 0\n", unit, m.vertices.size(), m.faces.size());
  for (const auto& v : m.vertices) out += fmt::format("{:.17g} {:.17g} {:.17g}\n", v.x() * k, v.y() * k, v.z() * k);
  for (const auto& f : m.faces) out += fmt::format("3 {} {} {}\n", f[0], f[1], f[2]);
  return out;
}

}  // namespace

std::string encode_mesh(const Mesh& mesh, const std::string& extension, LengthUnit unit) {
  const double k = 1.0 / metres_per(unit);
  const std::string u = to_string(unit);
  std::string ext = extension;
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".stl") return binary_stl(mesh, k, u);
  if (ext == ".obj") return obj(mesh, k, u);
  if (ext == ".ply") return ply(mesh, k, u);
  if (ext == ".off") return off(mesh, k, u);
  throw Error(fmt::format("unknown mesh format '{}'; use .stl, .obj, .ply or .off", ext));
}

void save_mesh(const Mesh& mesh, const std::filesystem::path& path, LengthUnit unit) {
  std::string bytes;
  try {
    bytes = encode_mesh(mesh, path.extension().string(), unit);
  } catch (const Error& e) {
    throw Error(fmt::format("cannot write '{}': {}", path.string(), e.what()));
  }
  write_file_atomically(path, bytes);
}

void save_mesh_ascii_stl(const Mesh& mesh, const std::filesystem::path& path, LengthUnit unit) {
  write_file_atomically(path, ascii_stl(mesh, 1.0 / metres_per(unit), to_string(unit)));
}

}  // namespace clumpkit::shape
