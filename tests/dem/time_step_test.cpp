// Time-step estimates (time_step.hpp) against their closed forms: Rayleigh on the smallest
// sphere, T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766); the Hertz contact time of the lightest
// head-on pair at the impact speed; and the refusals that name the step to use.
#include "clumpkit/dem/engine/time_step.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <numbers>

using namespace clumpkit;
using namespace clumpkit::dem;

namespace {

// Two sphere sizes of one material (G 10 MPa, nu 0.25, 1000 kg/m^3), one of two materials per size.
World two_sizes() {
  World w;
  w.materials = {{{youngs_modulus(1e7, 0.25), 0.25}, 1000}, {{youngs_modulus(4e7, 0.3), 0.3}, 2500}};
  w.interactions.assign(4, Interaction{});
  add_sphere(w, 1e-3, 1000, 0, {0, 0, 0});
  add_sphere(w, 0.4e-3, 1000, 0, {0, 0, 0.01});
  add_sphere(w, 0.3e-3, 2500, 1, {0, 0, 0.02});  // stiffer and denser: its own Rayleigh step
  return w;
}

double rayleigh(double r, double rho, double G, double nu) {  // T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766)
  return std::numbers::pi * r * std::sqrt(rho / G) / (0.1631 * nu + 0.8766);
}

}  // namespace

TEST(TimeStep, RayleighIsTheSmallestSpheresOverItsOwnMaterial) {
  const World w = two_sizes();
  const TimeStepEstimate e = estimate_time_step(w, 0);
  const double expected = std::min({rayleigh(1e-3, 1000, 1e7, 0.25), rayleigh(0.4e-3, 1000, 1e7, 0.25),
                                    rayleigh(0.3e-3, 2500, 4e7, 0.3)});
  EXPECT_NEAR(e.rayleigh, expected, 1e-12 * expected);
  EXPECT_NEAR(e.rayleigh, rayleigh(0.3e-3, 2500, 4e7, 0.3), 1e-12 * expected);  // the small stiff one
  EXPECT_TRUE(std::isinf(e.hertz));  // no impact speed: no Hertz estimate
  EXPECT_EQ(e.critical(), e.rayleigh);
}

TEST(TimeStep, HertzIsTheShortestContactOfTwoEqualSpheresAtTheImpactSpeed) {
  const World w = two_sizes();
  const double v = 2;
  const TimeStepEstimate e = estimate_time_step(w, v);
  double expected = INFINITY;
  for (const auto& s : w.spheres) {  // T = 2.87 (m*^2 / (R* E*^2 v))^(1/5), m* = m/2, R* = R/2
    const ElasticProperties& el = w.materials[s.material].elastic;
    const double E = 1 / (2 * (1 - el.poisson_ratio * el.poisson_ratio) / el.youngs_modulus);
    const double m = w.bodies[s.body].mass / 2, r = s.radius / 2;
    expected = std::min(expected, 2.87 * std::pow(m * m / (r * E * E * v), 0.2));
  }
  EXPECT_NEAR(e.hertz, expected, 1e-12 * expected);
  EXPECT_EQ(e.critical(), std::min(e.rayleigh, e.hertz));
  // A faster impact is a shorter contact: T ~ v^(-1/5).
  EXPECT_NEAR(estimate_time_step(w, 32 * v).hertz, e.hertz / 2, 1e-12 * e.hertz);
}

TEST(TimeStep, ALongStepIsRefusedWithTheStepToUse) {
  const World w = two_sizes();
  const TimeStepEstimate e = estimate_time_step(w, 1);
  EXPECT_NO_THROW(check_time_step(w, 0.2 * e.rayleigh, 0.3, 1, false));
  test::expect_error([&] { check_time_step(w, 0.5 * e.rayleigh, 0.3, 1, false); }, "is 50 % of the Rayleigh step");
  test::expect_error([&] { check_time_step(w, 0.5 * e.rayleigh, 0.3, 1, false); },
                     fmt::format("use dt <= {:.3g} s", 0.3 * e.rayleigh));
  EXPECT_NO_THROW(check_time_step(w, 0.5 * e.rayleigh, 0.3, 1, true));  // forced
  test::expect_error([&] { check_time_step(w, 0, 0.3, 1, true); }, "must be positive");
  test::expect_error([&] { check_time_step(w, -1e-6, 0.3, 1, true); }, "must be positive");
  // A contact resolved in fewer than ten steps, even inside the Rayleigh fraction.
  const double fast = 1e4;  // m/s: a contact shorter than the Rayleigh step
  const TimeStepEstimate f = estimate_time_step(w, fast);
  ASSERT_GT(0.25 * f.rayleigh, 0.1 * f.hertz);
  test::expect_error([&] { check_time_step(w, 0.25 * f.rayleigh, 0.3, fast, false); }, "in fewer than 10 steps");
}
