#include "support/test_meshes.hpp"

#include "clumpkit/shape/seed_shapes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

namespace clumpkit::test {

shape::Mesh box(double a, double b, double c) {
  shape::Mesh m;
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back((i & 1) * a, ((i >> 1) & 1) * b, ((i >> 2) & 1) * c);
  // Corner index = x + 2y + 4z; each face wound counter-clockwise seen from outside.
  m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

shape::Mesh unit_tetrahedron(double s) {
  shape::Mesh m;
  m.vertices = {{0, 0, 0}, {s, 0, 0}, {0, s, 0}, {0, 0, s}};
  m.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

shape::ClumpDocument asymmetric_clump() {
  shape::ClumpDocument d;
  d.clump = shape::canonical_clump({{{0, 0, 0}, 1.0e-3}, {{1.2e-3, 0.2e-3, 0}, 0.7e-3},
                                    {{-0.9e-3, 0.5e-3, 0.1e-3}, 0.5e-3}, {{0.3e-3, -0.8e-3, 0.3e-3}, 0.45e-3}});
  d.clump.density = 1500;
  return d;
}

shape::Mesh joined(const shape::Mesh& a, const shape::Mesh& b) {
  shape::Mesh out = a;
  const int off = static_cast<int>(out.vertices.size());
  out.vertices.insert(out.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto f : b.faces) out.faces.push_back({f[0] + off, f[1] + off, f[2] + off});
  return out;
}

shape::Mesh overlapping_cubes() {
  return joined(box(1, 1, 1),
                shape::transformed(box(1, 1, 1), Eigen::Matrix3d::Identity(), Eigen::Vector3d::Constant(0.5)));
}

shape::Mesh ball(double r, const Eigen::Vector3d& c) {
  shape::SeedShape s;
  s.length = s.width = s.thickness = 2 * r;
  return shape::transformed(shape::make_seed(s, {40, 32}), Eigen::Matrix3d::Identity(), c);
}

shape::Mesh dumbbell() {
  const int rings = 160, segments = 48;
  return shape::pole_to_pole_mesh(rings, segments, [&](int k, int j) -> Eigen::Vector3d {
    const double x = -3.0 + 6.0 * k / rings, c = 2.2, knob = 0.8, shaft = 0.35;
    const auto cap = [&](double d) { return d < knob ? std::sqrt(knob * knob - d * d) : 0.0; };
    const double kr = std::max(cap(std::abs(x - c)), cap(std::abs(x + c))), s = std::abs(x) <= c ? shaft : 0.0;
    const double r = std::sqrt(kr * kr + s * s), th = 2 * std::numbers::pi * j / segments;
    return {x, r * std::cos(th), r * std::sin(th)};
  });
}

shape::Mesh hollow_ball(double R, double r) {
  shape::Mesh cavity = ball(r);
  shape::flip_orientation(cavity);
  return joined(ball(R), cavity);
}

std::filesystem::path scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "_" + info->name() : "clumpkit";
  for (auto& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  const auto dir = std::filesystem::temp_directory_path() / ("clumpkit_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

}  // namespace clumpkit::test
