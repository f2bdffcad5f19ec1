// Mesh walls: one contact per face/edge/vertex, the same impact as on an analytic plane, and
// prescribed motion carrying a resting sphere.
#include "clumpkit/dem/engine/neighbour_list.hpp"
#include "clumpkit/dem/engine/step.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace clumpkit::dem;

namespace {

World seed_world(double e, double mu) {
  World w;
  w.materials = {{{5e6, 0.3}, 2500}};
  set_interaction(w, 0, 0, {e, mu, 0});
  return w;
}

// A 4 x 4 mm square in z = 0 made of a fan of 8 triangles around the centre vertex.
MeshWall fan(const WallMotion& motion = {}) {
  std::vector<Eigen::Vector3d> v{{0, 0, 0}};
  const double h = 2e-3;
  const Eigen::Vector3d ring[] = {{h, 0, 0}, {h, h, 0}, {0, h, 0}, {-h, h, 0}, {-h, 0, 0}, {-h, -h, 0}, {0, -h, 0}, {h, -h, 0}};
  for (const auto& p : ring) v.push_back(p);
  std::vector<std::array<int, 3>> t;
  for (int k = 0; k < 8; ++k) t.push_back({0, 1 + k, 1 + (k + 1) % 8});
  return make_mesh_wall(v, t, 0, motion);
}

}  // namespace

TEST(MeshWall, OneContactAtASharedVertexOrEdge) {
  const MeshWall m = fan();
  const double r = 1e-3;
  // Above the centre vertex shared by 8 triangles, slightly overlapping.
  auto c = mesh_contacts(m, {0, 0, 0.99 * r}, r);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c[0].distance, 0.99 * r, 1e-15);
  // Above the middle of an edge shared by two triangles.
  c = mesh_contacts(m, {1e-3, 0, 0.99 * r}, r);
  ASSERT_EQ(c.size(), 1u);
  // Over a face interior near its edge: still one contact.
  c = mesh_contacts(m, {1e-3, 0.05e-3, 0.98 * r}, r);
  ASSERT_EQ(c.size(), 1u);
  // Beside the outer rim (a convex edge): one edge contact.
  c = mesh_contacts(m, {2.5e-3, 0.5e-3, 0.2e-3}, r);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].feature, Feature::edge);
  EXPECT_TRUE(mesh_contacts(m, {0, 0, 1.01 * r}, r).empty());
  // Off-centre, deep enough that coplanar neighbours' edges fall inside the overlap disk.
  EXPECT_EQ(mesh_contacts(m, {0.3e-3, 0.2e-3, 0.954 * r}, r).size(), 1u);
}

TEST(MeshWall, ConcaveCornerGivesOneContactPerFace) {
  // An L: floor z = 0 and wall x = 0, each two triangles, sharing the edge along y.
  const double h = 4e-3;
  const std::vector<Eigen::Vector3d> v{{0, 0, 0}, {h, 0, 0}, {h, h, 0}, {0, h, 0}, {0, 0, h}, {0, h, h}};
  const MeshWall m = make_mesh_wall(v, {{0, 1, 2}, {0, 2, 3}, {0, 3, 5}, {0, 5, 4}}, 0);
  const double r = 1e-3;
  const auto c = mesh_contacts(m, {0.99 * r, 2e-3, 0.99 * r}, r);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].feature, Feature::face);
  EXPECT_EQ(c[1].feature, Feature::face);
}

TEST(MeshWall, RestingSphereCarriesItsWeightOnASharedVertex) {
  World w = seed_world(0.3, 0.5);
  w.gravity = {0, 0, -9.81};
  w.meshes.push_back(fan());
  const double r = 1e-3;
  const int b = add_sphere(w, r, 2500, 0, {0, 0, 1.001 * r});
  const double E = effective_youngs(w.materials[0].elastic, w.materials[0].elastic);
  w.dt = 0.02 * hertz_contact_time(w.bodies[b].mass, r, E, 0.1);
  while (w.time < 0.05) step(w);
  EXPECT_NEAR(wall_reactions(w).meshes[0].z() / (-w.bodies[b].mass * 9.81), 1, 1e-3);  // one contact, not eight
  EXPECT_EQ(contact_count(w), 1u);
}

TEST(MeshWall, ImpactMatchesTheAnalyticPlane) {
  const double r = 1e-3, v0 = 0.5;
  double e_out[2];
  for (int mesh = 0; mesh < 2; ++mesh) {
    World w = seed_world(0.5, 0.0);
    if (mesh) w.meshes.push_back(fan());
    else w.planes.push_back({{0, 0, 0}, {0, 0, 1}, 0});
    const int b = add_sphere(w, r, 2500, 0, {0.3e-3, 0.2e-3, 1.001 * r});
    w.bodies[b].v = {0, 0, -v0};
    const double E = effective_youngs(w.materials[0].elastic, w.materials[0].elastic);
    w.dt = hertz_contact_time(w.bodies[b].mass, r, E, v0) / 400;
    while (w.time < 2e-3) step(w);
    e_out[mesh] = w.bodies[b].v.z() / v0;
  }
  EXPECT_NEAR(e_out[1], e_out[0], 1e-9);
  EXPECT_NEAR(e_out[1], 0.5, 0.01);
}

TEST(MeshWall, MovingPlateLiftsARestingSphere) {
  World w = seed_world(0.3, 0.5);
  w.gravity = {0, 0, -9.81};
  WallMotion up;
  up.velocity = {0, 0, 0.05};
  up.start = 0.02;
  up.end = 0.1;
  w.meshes.push_back(fan(up));
  const double r = 1e-3;
  const int b = add_sphere(w, r, 2500, 0, {0, 0, 1.001 * r});
  const double E = effective_youngs(w.materials[0].elastic, w.materials[0].elastic);
  w.dt = 0.02 * hertz_contact_time(w.bodies[b].mass, r, E, 0.1);
  while (w.time < 0.08) step(w);
  EXPECT_NEAR(w.bodies[b].v.z(), 0.05, 2e-3);                                   // carried along
  EXPECT_NEAR(w.bodies[b].x.z() - r, 0.05 * (0.08 - 0.02), 5e-5);              // by the plate's travel
}

TEST(MeshWall, VelocityAndAngleProfiles) {
  WallMotion m;
  m.velocity_profile = {{0.0, {0, 0, 0}}, {0.1, {0, 0, 0.1}}, {0.2, {0, 0, 0.1}}};  // ramp, then hold
  m.angle_profile = {{0.0, 0.0}, {1.0, 1.5707963267948966}};
  EXPECT_NEAR(m.displacement(0.1).z(), 0.5 * 0.1 * 0.1, 1e-15);           // area under the ramp
  EXPECT_NEAR(m.displacement(0.15).z(), 0.005 + 0.05 * 0.1, 1e-15);
  EXPECT_NEAR(m.displacement(0.3).z(), 0.005 + 0.01, 1e-15);               // zero velocity after the profile
  EXPECT_NEAR(m.translation_velocity(0.05).z(), 0.05, 1e-15);
  EXPECT_EQ(m.translation_velocity(0.25).z(), 0.0);
  EXPECT_NEAR(m.angle(0.5), 0.7853981633974483, 1e-15);
  EXPECT_NEAR(m.angular_rate(0.5), 1.5707963267948966, 1e-15);
  EXPECT_NEAR(m.angle(2.0), 1.5707963267948966, 1e-15);                    // held at the end value
  EXPECT_EQ(m.angular_rate(2.0), 0.0);
  // The wall's velocity is the derivative of its placement.
  MeshWall w = fan(m);
  const double t = 0.15, h = 1e-7;  // while translating and rotating
  move_wall(w, t - h);
  const Eigen::Vector3d a = w.vertices[2];
  move_wall(w, t + h);
  const Eigen::Vector3d b = w.vertices[2];
  move_wall(w, t);
  const Eigen::Vector3d v = wall_velocity(w, w.vertices[2], t);
  EXPECT_GT(v.norm(), 1e-3);
  EXPECT_LT(((b - a) / (2 * h) - v).norm(), 1e-6 * v.norm());
}
