// libdem against closed forms: Hertz impacts (contact time, restitution), sliding on an
// incline, a free rigid body, an elastic gas in a box.
#include "clumpkit/dem/engine/neighbour_list.hpp"
#include "clumpkit/dem/engine/step.hpp"
#include "clumpkit/dem/engine/time_step.hpp"
#include "clumpkit/dem/engine/world_measures.hpp"
#include "support/clump_pour.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

using namespace clumpkit::dem;

namespace {

constexpr double pi = std::numbers::pi;

World world_with(double restitution, double friction) {
  World w;
  w.materials = {{{5e6, 0.3}, 2500}};  // E 5 MPa, nu 0.3
  set_interaction(w, 0, 0, {restitution, friction, 0});
  return w;
}

struct Impact {
  double restitution, contact_time, expected_time;
  double max_overlap, expected_overlap;  // m: the largest overlap seen, and Hertz's (15 m* v^2 / (16 E* sqrt(R*)))^(2/5)
};

// A sphere (r 1 mm) hits a plane, or an equal sphere head-on, at v0; gravity off.
Impact impact(double e, bool on_sphere) {
  World w = world_with(e, 0.0);
  const double r = 1e-3, v0 = 0.5;
  const int a = add_sphere(w, r, 2500, 0, {0, 0, 1.001 * r});
  int b = -1;
  if (on_sphere) {
    w.bodies[a].x = {0, 0, 1.001 * r};
    b = add_sphere(w, r, 2500, 0, {0, 0, -1.001 * r});
    w.bodies[a].v = {0, 0, -v0 / 2};
    w.bodies[b].v = {0, 0, v0 / 2};
  } else {
    w.planes.push_back({{0, 0, 0}, {0, 0, 1}, 0});
    w.bodies[a].v = {0, 0, -v0};
  }
  const double m = w.bodies[a].mass;
  const double m_eff = on_sphere ? m / 2 : m, r_eff = on_sphere ? r / 2 : r;
  const double E = effective_youngs(w.materials[0].elastic, w.materials[0].elastic);
  const double T = hertz_contact_time(m_eff, r_eff, E, v0);
  w.dt = T / 400;
  double t_in = -1, t_out = -1, overlap = 0;
  for (int k = 0; k < 400000 && t_out < 0; ++k) {
    step(w);
    overlap = std::max(overlap, w.max_overlap_ratio * r);
    const bool touching = on_sphere ? (w.bodies[a].x - w.bodies[b].x).norm() < 2 * r : w.bodies[a].x.z() < r;
    if (touching && t_in < 0) t_in = w.time;
    if (!touching && t_in >= 0) t_out = w.time;
  }
  const double v_out = on_sphere ? w.bodies[a].v.z() - w.bodies[b].v.z() : w.bodies[a].v.z();
  return {v_out / v0, t_out - t_in, T, overlap, hertz_max_overlap(m_eff, r_eff, E, v0)};
}

}  // namespace

TEST(HertzImpact, RestitutionOnAPlaneAndOnASphere) {
  for (bool on_sphere : {false, true})
    for (double e : {0.3, 0.5, 0.9}) {
      SCOPED_TRACE(std::string(on_sphere ? "sphere" : "plane") + " e=" + std::to_string(e));
      const Impact i = impact(e, on_sphere);
      EXPECT_NEAR(i.restitution / e, 1, 0.02) << "restitution " << i.restitution;
      std::printf("e %.2f %s: restitution %.4f, contact time %.4g s (undamped Hertz %.4g s)\n", e, on_sphere ? "sphere" : "plane", i.restitution, i.contact_time, i.expected_time);
    }
}

TEST(HertzImpact, ContactTimeAndLargestOverlapMatchHertz) {
  for (bool on_sphere : {false, true}) {
    const Impact i = impact(1.0, on_sphere);  // undamped: Hertz's T = 2.87 (m*^2/(R* E*^2 v))^(1/5)
    EXPECT_NEAR(i.contact_time / i.expected_time, 1, 0.02) << (on_sphere ? "sphere" : "plane");
    EXPECT_NEAR(i.restitution, 1, 1e-3);
    EXPECT_NEAR(i.max_overlap / i.expected_overlap, 1, 0.01) << (on_sphere ? "sphere" : "plane");  // the piles' blow-up limit rests on it
  }
}

namespace {
// A flat three-sphere clump (equilateral, r 1 mm, centres 1.2 mm apart) resting on a plane
// tilted by theta: gravity at theta from the plane normal.
double slide_distance(double theta_deg, double mu, double seconds, double* acceleration) {
  World w = world_with(0.3, mu);
  w.planes.push_back({{0, 0, 0}, {0, 0, 1}, 0});
  const double th = theta_deg * pi / 180, g = 9.81;
  w.gravity = {g * std::sin(th), 0, -g * std::cos(th)};
  const double r = 1e-3, a = 1.2e-3 / std::sqrt(3.0);  // centre distance from the COM
  std::vector<std::pair<Eigen::Vector3d, double>> s;
  for (int k = 0; k < 3; ++k) s.push_back({{a * std::cos(2 * pi * k / 3), a * std::sin(2 * pi * k / 3), 0}, r});
  const double m = 3 * 2500 * 4.0 / 3 * pi * r * r * r;
  // Inertia of three point-like spheres plus their own 2/5 m r^2 (a test body: exact values do not matter here).
  const double mi = m / 3, ip = 3 * mi * (0.4 * r * r) + 3 * mi * a * a / 2;
  add_body(w, s, m, {ip, ip, 3 * mi * (0.4 * r * r) + 3 * mi * a * a}, 0, {0, 0, r * 0.999});
  const double E = effective_youngs(w.materials[0].elastic, w.materials[0].elastic);
  w.dt = 0.05 * hertz_contact_time(m / 3, r, E, 0.05);
  // Settle with the slope off first, so the clump starts at rest on the plane.
  const Eigen::Vector3d g_slope = w.gravity;
  w.gravity = {0, 0, -g};
  while (w.time < 0.05) step(w);
  for (auto& b : w.bodies) b.v.setZero(), b.L.setZero();
  w.gravity = g_slope;
  const double x0 = w.bodies[0].x.x(), t0 = w.time;
  double v_half = 0;
  while (w.time < t0 + seconds) {
    step(w);
    if (v_half == 0 && w.time >= t0 + seconds / 2) v_half = w.bodies[0].v.x();
  }
  if (acceleration) *acceleration = (w.bodies[0].v.x() - v_half) / (seconds / 2);
  return w.bodies[0].x.x() - x0;
}
}  // namespace

TEST(Incline, ClumpSticksBelowTheFrictionAngleAndSlidesAbove) {
  const double mu = 0.5, g = 9.81;  // friction angle atan(0.5) = 26.6 degrees
  double acc = 0;
  const double stuck = slide_distance(20, mu, 0.1, &acc);
  // Below the friction angle only the tangential spring yields (a micrometre), no sliding.
  EXPECT_LT(std::abs(stuck), 5e-6) << "moved " << stuck << " m below the friction angle";
  EXPECT_LT(std::abs(acc), 1e-3);
  const double th = 35 * pi / 180;
  const double slid = slide_distance(35, mu, 0.1, &acc);
  EXPECT_GT(slid, 1e-3);
  EXPECT_NEAR(acc / (g * (std::sin(th) - mu * std::cos(th))), 1, 0.05) << "a = " << acc;  // a = g (sin - mu cos)
}

TEST(FreeBody, AsymmetricTopKeepsAngularMomentumAndEnergy) {
  World w = world_with(0.5, 0.5);
  add_body(w, {{{0, 0, 0}, 1e-3}}, 1.0, {1.0, 2.0, 3.0}, 0, {0, 0, 0},
           Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 1, 0).normalized())));
  w.bodies[0].L = {0.3, 2.0, 0.7};  // near the unstable middle axis: tumbling
  w.dt = 1e-3;
  const Eigen::Vector3d L0 = total_angular_momentum(w);
  const double E0 = kinetic_energy(w);
  double worst = 0;
  for (int k = 0; k < 100000; ++k) {
    step(w);
    worst = std::max(worst, std::abs(kinetic_energy(w) / E0 - 1));
  }
  EXPECT_LT((total_angular_momentum(w) - L0).norm() / L0.norm(), 1e-10);  // round-off over 1e5 steps
  EXPECT_LT(worst, 1e-5) << worst;  // symplectic splitting: bounded, no drift
}

TEST(FreeBody, SymmetricTopPrecessesAtTheEulerRate) {
  // I1 = I2 = 1, I3 = 2: Euler's equations in the body frame, dL/dt = L x w, turn (L_x, L_y)
  // about the symmetry axis at Omega = L3 (1/I1 - 1/I3), counter-clockwise seen from +z.
  World w = world_with(0.5, 0.5);
  add_body(w, {{{0, 0, 0}, 1e-3}}, 1.0, {1.0, 1.0, 2.0}, 0, {0, 0, 0});
  w.bodies[0].L = {0.3, 0.0, 1.0};
  w.dt = 1e-3;
  const double Omega = 1.0 * (2.0 - 1.0) / (1.0 * 2.0);
  for (int k = 0; k < 5000; ++k) step(w);
  const Eigen::Vector3d Lb = w.bodies[0].q.conjugate() * w.bodies[0].L;
  const double angle = std::atan2(Lb.y(), Lb.x());
  EXPECT_NEAR(angle, std::remainder(Omega * w.time, 2 * pi), 1e-4);
  EXPECT_NEAR(Lb.z(), 1.0, 1e-8);  // the X/Y sub-rotations move L_z by O(dt^2), bounded
  EXPECT_NEAR(std::hypot(Lb.x(), Lb.y()), 0.3, 1e-8);
}

TEST(ElasticGas, EnergyIsConservedWithoutDampingOrFriction) {
  World w = world_with(1.0, 0.0);
  const double L = 8e-3, r = 0.5e-3;
  for (int k = 0; k < 3; ++k) {
    w.planes.push_back({Eigen::Vector3d::Zero(), Eigen::Vector3d::Unit(k), 0});
    w.planes.push_back({Eigen::Vector3d::Constant(L), -Eigen::Vector3d::Unit(k), 0});
  }
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) {
        const int b = add_sphere(w, r, 2500, 0, {(i + 0.5) * L / 4, (j + 0.5) * L / 4, (k + 0.5) * L / 4});
        w.bodies[b].v = {u(rng), u(rng), u(rng)};
      }
  const double E = effective_youngs(w.materials[0].elastic, w.materials[0].elastic);
  w.dt = hertz_contact_time(w.bodies[0].mass / 2, r / 2, E, 2.0) / 100;
  const double E0 = kinetic_energy(w);
  int contacts = 0;
  for (int s = 0; s < 20000; ++s) {
    step(w);
    contacts += static_cast<int>(contact_count(w));
  }
  EXPECT_GT(contacts, 100);  // the spheres did collide
  // Compare at an instant with no contact open, when no energy is stored in an overlap.
  for (int s = 0; s < 100000 && contact_count(w) > 0; ++s) step(w);
  ASSERT_EQ(contact_count(w), 0u);
  EXPECT_NEAR(kinetic_energy(w) / E0, 1, 2e-3);
}

namespace {
// A sphere (r 1 mm) rolling without slip on a plane at v0 under rolling friction mu_r.
// (m + I/R^2) a = -mu_r N gives a = -(5/7) mu_r g and the stop distance v0^2 / (2 |a|).
// How far a sphere rolling at v0 on a plane goes before it stops (or `give_up`, when it is that far).
double rolling_stop_distance(RollingModel model, double mu_r, double v0, double give_up = INFINITY) {
  World w = world_with(0.3, 0.8);
  set_interaction(w, 0, 0, {0.3, 0.8, mu_r});
  w.rolling = model;
  w.gravity = {0, 0, -9.81};
  w.planes.push_back({{0, 0, 0}, {0, 0, 1}, 0});
  const double r = 1e-3;
  const int b = add_sphere(w, r, 2500, 0, {0, 0, r});
  const double E = effective_youngs(w.materials[0].elastic, w.materials[0].elastic);
  w.dt = 0.02 * hertz_contact_time(w.bodies[b].mass, r, E, 0.05);
  while (w.time < 0.05) step(w);  // settle on the plane
  Body& s = w.bodies[b];
  s.v = {v0, 0, 0};
  s.L = s.inertia.x() * Eigen::Vector3d(0, v0 / r, 0);  // rolling: w = v/r about +y
  const double x0 = s.x.x();
  double last = x0;
  for (int k = 0; k < 5000000; ++k) {
    step(w);
    if (w.bodies[b].v.x() <= 1e-5) break;
    last = w.bodies[b].x.x();
    if (last - x0 > give_up) break;
  }
  return last - x0;
}
}  // namespace

TEST(RollingFriction, RollingSphereStopsWhereTheModelPredicts) {
  const double mu_r = 0.1, v0 = 0.05, g = 9.81;
  const double predicted = v0 * v0 / (2 * 5.0 / 7.0 * mu_r * g);
  for (RollingModel m : {RollingModel::standard, RollingModel::cdt, RollingModel::epsd}) {
    const double d = rolling_stop_distance(m, mu_r, v0);
    // EPSD: the spring first loads elastically, then slides at the same limit torque.
    EXPECT_NEAR(d / predicted, 1, m == RollingModel::epsd ? 0.05 : 0.03) << static_cast<int>(m) << ": " << d << " m";
  }
  EXPECT_GT(rolling_stop_distance(RollingModel::none, mu_r, v0, 6 * predicted), 5 * predicted);  // without it, it rolls on
}

TEST(Packing, SettledEqualSpheresReachARandomPackingFraction) {
  World w = world_with(0.3, 0.3);
  w.gravity = {0, 0, -9.81};
  const double L = 10e-3, r = 0.5e-3;
  for (int k = 0; k < 3; ++k) {
    w.planes.push_back({Eigen::Vector3d::Zero(), Eigen::Vector3d::Unit(k), 0});
    if (k < 2) w.planes.push_back({Eigen::Vector3d::Constant(L), -Eigen::Vector3d::Unit(k), 0});
  }
  // A loose cubic lattice with random jitter, dropped into the box.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  int n = 0;
  for (int k = 0; k < 10; ++k)
    for (int i = 0; i < 8; ++i)
      for (int j = 0; j < 8; ++j, ++n)
        add_sphere(w, r, 2500, 0, {(i + 0.5 + u(rng)) * 1.2 * r * 2 * 0.98, (j + 0.5 + u(rng)) * 1.2 * r * 2 * 0.98,
                                    (k + 0.5) * 2.6 * r});
  const double E = effective_youngs(w.materials[0].elastic, w.materials[0].elastic);
  w.dt = 0.08 * hertz_contact_time(w.bodies[0].mass / 2, r / 2, E, 0.5);
  while (w.time < 0.3) step(w);
  EXPECT_LT(kinetic_energy(w), 1e-9);
  // Solid fraction in a core away from the walls and the free surface: sample points.
  double top = 0;
  for (const auto& b : w.bodies) top = std::max(top, b.x.z());
  const Eigen::Vector3d lo(3 * r, 3 * r, 3 * r), hi(L - 3 * r, L - 3 * r, top - 3 * r);
  ASSERT_GT(hi.z(), lo.z() + 4 * r);
  std::uniform_real_distribution<double> uu(0, 1);
  int in = 0, total = 40000;
  for (int s = 0; s < total; ++s) {
    const Eigen::Vector3d p = lo + Eigen::Vector3d(uu(rng), uu(rng), uu(rng)).cwiseProduct(hi - lo);
    for (const auto& b : w.bodies)
      if ((b.x - p).squaredNorm() < r * r) {
        ++in;
        break;
      }
  }
  const double phi = static_cast<double>(in) / total;
  EXPECT_GT(phi, 0.55) << "solid fraction " << phi;  // random loose packing ~0.55-0.60,
  EXPECT_LT(phi, 0.66) << "solid fraction " << phi;  // random close packing 0.64
  std::printf("settled solid fraction %.3f (%d spheres)\n", phi, n);
}

TEST(Threads, PourOfClumpsIsBitIdenticalOnOneTwoAndThreeThreads) {
  // 250 three-sphere clumps (750 spheres, above libdem's 512-sphere threshold for threads)
  // poured into a box with friction and rolling friction settle to the same state bit for bit.
  // Three threads: the middle one's spheres are reached by cross entries from below and its
  // rows reach past it.
  const auto run = [](int threads) {
    World w = clumpkit::test::clump_pour(250, 3, threads);
    for (int s = 0; s < 45000; ++s) step(w);
    return w;
  };
  const World a = run(1);
  ASSERT_GE(a.spheres.size(), 512u);
  ASSERT_GT(contact_count(a), 100u);  // a bed, not a free fall
  for (int threads : {2, 3}) {
    SCOPED_TRACE(threads);
    const World b = run(threads);
    for (std::size_t k = 0; k < a.bodies.size(); ++k) {
      EXPECT_EQ(a.bodies[k].x, b.bodies[k].x) << k;
      EXPECT_EQ(a.bodies[k].L, b.bodies[k].L) << k;
    }
  }
}

TEST(HertzImpact, BlowUpLimitIsOneAndAHalfHertzOverlapsAboveItsFloor) {
  // A sesame seed of the smallest size class (2.24 mg) landing on its smallest sphere (0.22 mm) at
  // 1.0 m/s (the fall from the top of the insertion region at scale 0.4, 51 mm): a stiff seed stays
  // at the floor, a soft one gets 1.5 x Hertz's largest overlap against a rigid wall.
  const double m = 2.24e-6, r = 2.2e-4, v = std::sqrt(2 * 9.81 * 0.051);
  const ElasticProperties stiff{youngs_modulus(1e9, 0.3), 0.3}, soft{youngs_modulus(2.5e6, 0.3), 0.3};
  EXPECT_DOUBLE_EQ(overlap_limit(0.2, m, r, stiff, v), 0.2);
  const double hertz = hertz_max_overlap(m, r, soft.youngs_modulus / (1 - 0.09), v) / r;
  EXPECT_GT(hertz, 0.2);  // the drop that cost make run two piles at G 2.5 MPa
  EXPECT_NEAR(overlap_limit(0.2, m, r, soft, v), 1.5 * hertz, 1e-12);
}
