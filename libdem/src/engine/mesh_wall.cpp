#include "clumpkit/dem/engine/mesh_wall.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <numeric>
#include <set>

namespace clumpkit::dem {

MeshWall make_mesh_wall(const std::vector<Eigen::Vector3d>& vertices, const std::vector<std::array<int, 3>>& triangles,
                        int material, const WallMotion& motion) {
  MeshWall w;
  w.rest = vertices;
  w.triangles = triangles;
  w.material = material;
  w.motion = motion;
  w.motion.axis.normalize();
  move_wall(w, 0);
  return w;
}

Eigen::Vector3d WallMotion::translation_velocity(double t) const {
  Eigen::Vector3d v = moving(t) ? velocity : Eigen::Vector3d::Zero();
  const auto& p = velocity_profile;
  for (std::size_t k = 0; k + 1 < p.size(); ++k)
    if (t >= p[k].first && t < p[k + 1].first) {
      const double f = (t - p[k].first) / (p[k + 1].first - p[k].first);
      v += (1 - f) * p[k].second + f * p[k + 1].second;
    }
  return v;
}

Eigen::Vector3d WallMotion::displacement(double t) const {
  Eigen::Vector3d d = velocity * active_time(t);
  const auto& p = velocity_profile;  // trapezoids of the piecewise-linear velocity
  for (std::size_t k = 0; k + 1 < p.size() && t > p[k].first; ++k) {
    const double t1 = std::min(t, p[k + 1].first), h = t1 - p[k].first;
    const double f = h / (p[k + 1].first - p[k].first);
    const Eigen::Vector3d v1 = (1 - f) * p[k].second + f * p[k + 1].second;
    d += 0.5 * h * (p[k].second + v1);
  }
  return d;
}

double WallMotion::angle(double t) const {
  double a = angular_velocity * active_time(t);
  const auto& p = angle_profile;
  if (p.empty()) return a;
  if (t <= p.front().first) return a + p.front().second;
  if (t >= p.back().first) return a + p.back().second;
  for (std::size_t k = 0; k + 1 < p.size(); ++k)
    if (t < p[k + 1].first) {
      const double f = (t - p[k].first) / (p[k + 1].first - p[k].first);
      return a + (1 - f) * p[k].second + f * p[k + 1].second;
    }
  return a;
}

double WallMotion::angular_rate(double t) const {
  double w = moving(t) ? angular_velocity : 0;
  const auto& p = angle_profile;
  for (std::size_t k = 0; k + 1 < p.size(); ++k)
    if (t >= p[k].first && t < p[k + 1].first) w += (p[k + 1].second - p[k].second) / (p[k + 1].first - p[k].first);
  return w;
}

void move_wall(MeshWall& w, double t) {
  const Eigen::AngleAxisd R(w.motion.angle(t), w.motion.axis.normalized());
  const Eigen::Vector3d d = w.motion.displacement(t);
  w.vertices.resize(w.rest.size());
  for (std::size_t i = 0; i < w.rest.size(); ++i)
    w.vertices[i] = R * (w.rest[i] - w.motion.axis_point) + w.motion.axis_point + d;
}

Eigen::Vector3d wall_velocity(const MeshWall& w, const Eigen::Vector3d& q, double t) {
  const Eigen::Vector3d p = w.motion.axis_point + w.motion.displacement(t);
  return w.motion.translation_velocity(t) + w.motion.angular_rate(t) * w.motion.axis.normalized().cross(q - p);
}

namespace {

struct Closest {
  Eigen::Vector3d point;
  Feature feature;
  int a = -1, b = -1;  // local corner indices: face (-1, -1), edge (a, b), vertex (a, -1)
};

// Closest point on triangle (p0, p1, p2) to c, with the feature it lies on (Ericson, Real-Time
// Collision Detection, 5.1.5).
Closest closest_on_triangle(const Eigen::Vector3d& c, const Eigen::Vector3d& A, const Eigen::Vector3d& B,
                            const Eigen::Vector3d& C) {
  const Eigen::Vector3d ab = B - A, ac = C - A, ap = c - A;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {A, Feature::vertex, 0, -1};
  const Eigen::Vector3d bp = c - B;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {B, Feature::vertex, 1, -1};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return {A + d1 / (d1 - d3) * ab, Feature::edge, 0, 1};
  const Eigen::Vector3d cp = c - C;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {C, Feature::vertex, 2, -1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return {A + d2 / (d2 - d6) * ac, Feature::edge, 0, 2};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return {B + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (C - B), Feature::edge, 1, 2};
  const double denom = 1 / (va + vb + vc);
  return {A + ab * (vb * denom) + ac * (vc * denom), Feature::face, -1, -1};
}

std::uint64_t edge_key(int a, int b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint32_t>(std::max(a, b));
}

}  // namespace

std::vector<MeshContact> mesh_contacts(const MeshWall& w, const Eigen::Vector3d& c, double r) {
  std::vector<int> all(w.triangles.size());
  std::iota(all.begin(), all.end(), 0);
  return mesh_contacts(w, c, r, all);
}

std::vector<MeshContact> mesh_contacts(const MeshWall& w, const Eigen::Vector3d& c, double r,
                                       std::span<const int> candidates) {
  struct Candidate {
    int tri;
    Closest cl;
    double d;
  };
  std::vector<Candidate> cand;
  for (const int t : candidates) {
    const auto& T = w.triangles[t];
    const Eigen::Vector3d &A = w.vertices[T[0]], &B = w.vertices[T[1]], &C = w.vertices[T[2]];
    const Eigen::Vector3d lo = A.cwiseMin(B).cwiseMin(C), hi = A.cwiseMax(B).cwiseMax(C);
    if ((c.array() < lo.array() - r).any() || (c.array() > hi.array() + r).any()) continue;
    const Closest cl = closest_on_triangle(c, A, B, C);
    const double d = (c - cl.point).norm();
    if (d < r) cand.push_back({static_cast<int>(t), cl, d});
  }
  std::vector<MeshContact> out;
  // A candidate whose closest point lies in the tangent plane of an accepted contact touches the
  // same flat surface (a coplanar neighbour, or the rim of the accepted face): not a new contact.
  const auto same_surface = [&](const Eigen::Vector3d& q) {
    for (const auto& a : out) {
      const Eigen::Vector3d n = (c - a.point).normalized();
      if (std::abs((q - a.point).dot(n)) < 1e-3 * r) return true;
    }
    return false;
  };
  std::sort(cand.begin(), cand.end(), [](const Candidate& x, const Candidate& y) { return x.d < y.d; });
  std::set<int> face_tris;                 // triangles with an accepted face contact
  std::set<int> touched_vertices;          // corners of triangles with accepted face or edge contacts
  std::set<std::uint64_t> edges_done;
  for (const auto& k : cand)
    if (k.cl.feature == Feature::face) {
      out.push_back({k.cl.point, k.d, Feature::face, static_cast<std::uint64_t>(k.tri)});
      face_tris.insert(k.tri);
      for (int v : w.triangles[k.tri]) touched_vertices.insert(v);
    }
  // Edge: one contact per edge, none when a triangle on that edge already has a face contact or
  // the point lies on an accepted contact's surface.
  for (const auto& k : cand) {
    if (k.cl.feature != Feature::edge) continue;
    const auto& T = w.triangles[k.tri];
    const int a = T[k.cl.a], b = T[k.cl.b];
    const std::uint64_t key = edge_key(a, b);
    if (edges_done.count(key)) continue;
    bool shadowed = face_tris.count(k.tri) > 0;
    for (int t : face_tris) {
      const auto& F = w.triangles[t];
      const bool has_a = std::find(F.begin(), F.end(), a) != F.end(), has_b = std::find(F.begin(), F.end(), b) != F.end();
      shadowed = shadowed || (has_a && has_b);
    }
    edges_done.insert(key);
    if (shadowed || same_surface(k.cl.point)) continue;
    out.push_back({k.cl.point, k.d, Feature::edge, key});
    touched_vertices.insert(a);
    touched_vertices.insert(b);
  }
  // Vertex: one contact per vertex, none when a face or edge contact already touches it.
  std::set<int> vertices_done;
  for (const auto& k : cand) {
    if (k.cl.feature != Feature::vertex) continue;
    const int v = w.triangles[k.tri][k.cl.a];
    if (vertices_done.count(v) || touched_vertices.count(v)) continue;
    bool shadowed = false;
    for (int t : face_tris)
      shadowed = shadowed || std::find(w.triangles[t].begin(), w.triangles[t].end(), v) != w.triangles[t].end();
    vertices_done.insert(v);
    if (shadowed || same_surface(k.cl.point)) continue;
    out.push_back({k.cl.point, k.d, Feature::vertex, static_cast<std::uint64_t>(v)});
  }
  return out;
}

}  // namespace clumpkit::dem
