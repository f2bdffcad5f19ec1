// Per-sphere masses that reproduce the union's mass properties where an engine sums spheres.
#include "clumpkit/shape/clump.hpp"
#include "clumpkit/shape/fit_clump.hpp"
#include "clumpkit/shape/mesh_io.hpp"
#include "clumpkit/shape/sphere_masses.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <numeric>

using namespace clumpkit::shape;

namespace {

struct Moments {
  double mass = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // balls of mass m_i about the origin
};

// What LAMMPS' rigid/small and Yade's clump sum: I = sum m (2/5 r^2 1 + |x|^2 1 - x x^T).
Moments summed(const std::vector<Sphere>& s, const std::vector<double>& m) {
  Moments out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Eigen::Vector3d& x = s[i].centre;
    out.mass += m[i];
    out.first += m[i] * x;
    out.inertia += m[i] * ((0.4 * s[i].radius * s[i].radius + x.squaredNorm()) * Eigen::Matrix3d::Identity() - x * x.transpose());
  }
  return out;
}

void expect_match(const Clump& c, const SphereMasses& m) {
  const Moments got = summed(c.spheres, m.mass);
  const double length = std::cbrt(c.union_unit.volume);
  const double moment = c.inertia().trace();
  for (double x : m.mass) EXPECT_GT(x, 0);
  EXPECT_NEAR(got.mass / c.mass(), 1, 1e-12);
  if (m.match >= MassMatch::centre) {
    EXPECT_LT(got.first.norm() / (c.mass() * length), 1e-10);
  }
  if (m.match >= MassMatch::axes) {
    for (auto [a, b] : {std::pair{0, 1}, std::pair{0, 2}, std::pair{1, 2}})
      EXPECT_LT(std::abs(got.inertia(a, b)) / moment, 1e-10) << a << b;
  }
  if (m.match == MassMatch::inertia) {
    EXPECT_LT((got.inertia - c.inertia()).norm() / moment, 1e-10);
  }
}

}  // namespace

TEST(SphereMasses, TwoEqualSpheresShareTheMassAndCannotCarryTheUnionInertia) {
  // Closed form: by symmetry each sphere carries M/2 and the barycentre is the midpoint; two balls
  // at +-0.4 mm of the overlap's union have a larger axial-to-transverse gap than the union, so the
  // inertia cannot be met with two masses and the solver says so.
  Clump c = canonical_clump({{{-0.4e-3, 0, 0}, 0.5e-3}, {{0.4e-3, 0, 0}, 0.5e-3}});
  c.density = 1000;
  const SphereMasses m = equivalent_sphere_masses(c.spheres, c.mass(), c.inertia());
  ASSERT_EQ(m.mass.size(), 2u);
  EXPECT_NEAR(m.mass[0] / c.mass(), 0.5, 1e-12);
  EXPECT_NEAR(m.mass[1] / c.mass(), 0.5, 1e-12);
  EXPECT_EQ(m.match, MassMatch::axes);
  expect_match(c, m);
}

TEST(SphereMasses, AnAsymmetricClumpGetsItsCentreOfMassBack) {
  Clump c = canonical_clump({{{0, 0, 0}, 1.0e-3}, {{1.2e-3, 0.2e-3, 0}, 0.7e-3}, {{-0.9e-3, 0.5e-3, 0.1e-3}, 0.5e-3},
                             {{0.3e-3, -0.8e-3, 0.3e-3}, 0.45e-3}});
  c.density = 1500;
  // Volume-proportional masses put the barycentre off the union COM: the trap being fixed.
  std::vector<double> w;
  for (const auto& s : c.spheres) w.push_back(std::pow(s.radius, 3));
  const double sum = std::accumulate(w.begin(), w.end(), 0.0);
  for (double& x : w) x *= c.mass() / sum;
  EXPECT_GT(summed(c.spheres, w).first.norm() / c.mass(), 1e-6);  // > 1 um off
  const SphereMasses m = equivalent_sphere_masses(c.spheres, c.mass(), c.inertia());
  EXPECT_GE(m.match, MassMatch::centre);
  expect_match(c, m);
}

TEST(SphereMasses, SpheresApartKeepTheirVolumeMassesAndCarryTheWholeTensor) {
  // Closed form: spheres that do not overlap are their union, so the volume-proportional masses
  // already give the exact tensor, and the closest masses are those.
  Clump c = canonical_clump({{{0, 0, 0}, 0.5e-3}, {{1.2e-3, 0.1e-3, 0}, 0.4e-3}, {{-0.2e-3, 1.1e-3, 0.3e-3}, 0.3e-3}});
  c.density = 800;
  const SphereMasses m = equivalent_sphere_masses(c.spheres, c.mass(), c.inertia());
  EXPECT_EQ(m.match, MassMatch::inertia) << to_string(m.match);
  double r3 = 0;
  for (const auto& s : c.spheres) r3 += std::pow(s.radius, 3);
  for (std::size_t i = 0; i < c.spheres.size(); ++i)
    EXPECT_NEAR(m.mass[i] / (c.mass() * std::pow(c.spheres[i].radius, 3) / r3), 1, 1e-6);
  expect_match(c, m);
}

TEST(SphereMasses, AFittedSesameClumpGetsItsCentreAndAxes) {
  // Overlapping spheres along a seed's axis hold less inertia per unit mass than their union
  // (the union's mass lies further out), so no positive masses give the whole tensor; the centre
  // of mass and the axes they do give.
  const Mesh mesh = load_mesh(clumpkit::test::source_path("meshes/sesame.stl"));
  FitOptions o;
  o.volume_samples = 15000;
  o.surface_samples = 1500;
  Clump c = canonical_clump(fit_clump(mesh, 15, o).spheres);
  c.density = 1019;
  const SphereMasses m = equivalent_sphere_masses(c.spheres, c.mass(), c.inertia());
  EXPECT_EQ(m.match, MassMatch::axes) << to_string(m.match);
  expect_match(c, m);
}
