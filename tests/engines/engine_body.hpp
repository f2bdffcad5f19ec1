#pragma once
// What an engine made of an exported clump, compared with the clump file: the body's mass, its
// principal moments, where its centre of mass sits among its spheres and how its principal axes
// lie against ours. The spheres' positions in space give the clump's pose (the rigid motion that
// carries our body-frame centres onto them, by the Kabsch SVD); the rest is read from the engine.
#include "clumpkit/shape/clump_document.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace clumpkit::test {

struct EngineBody {
  double mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();    // in space
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // columns: the engine's body axes in space
  Eigen::Vector3d moments = Eigen::Vector3d::Zero();   // about those axes
  std::vector<Eigen::Vector3d> spheres;                 // centres in space, in the clump's order
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();      // angular velocity, rad/s
};

// Rotation matrix of a unit quaternion (w, x, y, z): body axes as columns.
inline Eigen::Matrix3d rotation_of(double w, double x, double y, double z) {
  return Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
}

struct Pose {
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;  // where our body origin (the union COM) is in space
  double residual = 0;          // largest distance between a sphere and its posed template, m
};

// p_i = R c_i + t by least squares (Kabsch): H = sum (c_i - c)(p_i - p)^T = U S V^T, R = V D U^T.
inline Pose pose_of(const std::vector<shape::Sphere>& body, const std::vector<Eigen::Vector3d>& space) {
  Eigen::Vector3d cb = Eigen::Vector3d::Zero(), cs = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < body.size(); ++i) {
    cb += body[i].centre;
    cs += space[i];
  }
  cb /= static_cast<double>(body.size());
  cs /= static_cast<double>(body.size());
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < body.size(); ++i) h += (body[i].centre - cb) * (space[i] - cs).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
  Pose p{svd.matrixV() * d * svd.matrixU().transpose(), Eigen::Vector3d::Zero(), 0};
  p.translation = cs - p.rotation * cb;
  for (std::size_t i = 0; i < body.size(); ++i)
    p.residual = std::max(p.residual, (p.rotation * body[i].centre + p.translation - space[i]).norm());
  return p;
}

// Mass, moments and COM within `rel` (the COM relative to the equivalent radius), axes within
// `degrees`; `what` names the engine and path in the failure messages.
inline void expect_same_body(const shape::ClumpDocument& doc, const EngineBody& b, const std::string& what,
                             double rel = 1e-6, double degrees = 0.01) {
  SCOPED_TRACE(what);
  const shape::Clump& c = doc.clump;
  ASSERT_EQ(b.spheres.size(), c.spheres.size());
  const double r_eq = std::cbrt(3 * c.union_unit.volume / (4 * std::numbers::pi));
  const Pose pose = pose_of(c.spheres, b.spheres);
  EXPECT_LT(pose.residual / r_eq, 1e-9) << "the engine's spheres are not our clump moved rigidly";
  EXPECT_NEAR(b.mass / c.mass(), 1, rel) << "mass: engine " << b.mass << ", clumpkit " << c.mass();
  EXPECT_LT((b.com - pose.translation).norm() / r_eq, rel)
      << "centre of mass " << (b.com - pose.translation).norm() * 1e6 << " um from the union's";
  std::vector<bool> used(3, false);
  for (int k = 0; k < 3; ++k) {
    int best = 0;
    double dot = 0;
    for (int j = 0; j < 3; ++j) {
      const double d = std::abs(b.axes.col(k).normalized().dot(pose.rotation.col(j)));
      if (d > dot) dot = d, best = j;
    }
    EXPECT_FALSE(used[static_cast<std::size_t>(best)]) << "two engine axes along our axis " << best;
    used[static_cast<std::size_t>(best)] = true;
    const double angle = std::acos(std::min(1.0, dot)) * 180 / std::numbers::pi;
    EXPECT_LT(angle, degrees) << "engine axis " << k << " is " << angle << " deg off our axis " << best;
    const double want = c.density * c.principal_moments[best];
    EXPECT_NEAR(b.moments[k] / want, 1, rel) << "moment about axis " << best << ": engine " << b.moments[k]
                                             << ", clumpkit " << want;
  }
}

// The numbers of the last snapshot of a LAMMPS/LIGGGHTS dump (custom or local): one row each.
inline std::vector<std::vector<double>> last_snapshot(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<double>> rows;
  bool body = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("ITEM: TIMESTEP", 0) == 0) rows.clear(), body = false;
    if (line.rfind("ITEM: ATOMS", 0) == 0 || line.rfind("ITEM: ENTRIES", 0) == 0) {
      body = true;
      continue;
    }
    if (!body || line.rfind("ITEM", 0) == 0) continue;
    std::stringstream ss(line);
    std::vector<double> v;
    for (double x; ss >> x;) v.push_back(x);
    if (!v.empty()) rows.push_back(v);
  }
  return rows;
}

}  // namespace clumpkit::test
