#pragma once
// Small closed meshes with known mass properties, and scratch directories, for tests.
#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump_document.hpp"
#include "clumpkit/shape/fit_clump.hpp"
#include "clumpkit/shape/mesh.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace clumpkit::test {

// Axis-aligned box [0,a] x [0,b] x [0,c], outward oriented, 12 triangles.
shape::Mesh box(double a, double b, double c);
// Tetrahedron with corners 0, e_x, e_y, e_z (scaled by s), outward oriented.
shape::Mesh unit_tetrahedron(double s = 1.0);
// Two unit cubes overlapping by half in each direction, as one (self-intersecting) mesh.
shape::Mesh overlapping_cubes();
// Both meshes as one (no shared vertices): two shells.
shape::Mesh joined(const shape::Mesh& a, const shape::Mesh& b);
// A ball of radius r at c (make_seed's ellipsoid with L = W = T), outward oriented.
shape::Mesh ball(double r, const Eigen::Vector3d& c = Eigen::Vector3d::Zero());
// A ball of radius R with a concentric spherical cavity of radius r (the inner shell inward):
// one solid of two shells.
shape::Mesh hollow_ball(double R, double r);
// A dumbbell along x (a long bone): knobs of radius 0.8 at x = +-2.2 joined by a shaft of radius
// 0.35, length 6 in all; a surface of revolution.
shape::Mesh dumbbell();
// Four overlapping spheres of distinct radii, no symmetry (distinct moments), density 1500: the
// engines' and exporters' test clump.
shape::ClumpDocument asymmetric_clump();
// The fitter's defaults with fewer samples (15,000 volume, 1,500 surface): fits in a test's time.
inline shape::FitOptions quick_fit() {
  shape::FitOptions o;
  o.volume_samples = 15000;
  o.surface_samples = 1500;
  return o;
}
// A fresh empty directory under the system temp dir, named after the running test.
std::filesystem::path scratch_dir();
// Writes text (or bytes) to a file.
void write_text(const std::filesystem::path& path, const std::string& text);
// A whole file as text ("" when it cannot be read), and parsed as JSON.
std::string read_text(const std::filesystem::path& path);
nlohmann::json read_json(const std::filesystem::path& path);

// Runs f and expects clumpkit::Error whose message contains `part`.
template <class F>
void expect_error(F&& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no error thrown; expected one containing '" << part << "'";
  } catch (const clumpkit::Error& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

}  // namespace clumpkit::test
