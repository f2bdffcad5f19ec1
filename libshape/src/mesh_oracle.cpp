#include "mesh_oracle.hpp"

#include "cgal_mesh.hpp"
#include "clumpkit/error.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace clumpkit::shape {

using K = cgal::Kernel;
using Triangle = K::Triangle_3;
using TriangleIt = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, TriangleIt>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

struct MeshOracle::Impl {
  std::vector<Triangle> triangles;
  Tree tree;
  double jitter = 0;  // tiny shift for a line that meets an edge or vertex exactly
};

MeshOracle::MeshOracle(const Mesh& mesh) : impl_(std::make_unique<Impl>()), box_(bounds(mesh)) {
  impl_->triangles.reserve(mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto a = mesh.corner(f, 0), b = mesh.corner(f, 1), c = mesh.corner(f, 2);
    impl_->triangles.emplace_back(K::Point_3(a.x(), a.y(), a.z()), K::Point_3(b.x(), b.y(), b.z()),
                                  K::Point_3(c.x(), c.y(), c.z()));
  }
  impl_->tree.insert(impl_->triangles.cbegin(), impl_->triangles.cend());
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
  impl_->jitter = 1e-9 * box_.diagonal();
}

MeshOracle::~MeshOracle() = default;

std::vector<std::pair<double, double>> MeshOracle::inside_intervals_x(double y, double z) const {
  std::vector<double> xs;
  for (int attempt = 0; attempt < 4; ++attempt) {
    const double yy = y + attempt * impl_->jitter * 0.7548776662, zz = z + attempt * impl_->jitter * 0.5698402910;
    const K::Line_3 line(K::Point_3(0, yy, zz), K::Direction_3(1, 0, 0));
    std::vector<Tree::Primitive_id> hits;
    impl_->tree.all_intersected_primitives(line, std::back_inserter(hits));
    xs.clear();
    for (const auto& id : hits) {
      const Triangle& t = *id;
      // Plane n.(p - a) = 0 met by p = (x, yy, zz): x = a_x - (n_y (yy - a_y) + n_z (zz - a_z)) / n_x.
      const auto a = t.vertex(0);
      const auto n = CGAL::cross_product(t.vertex(1) - a, t.vertex(2) - a);
      if (n.x() == 0) continue;  // the line lies in the triangle's plane
      xs.push_back(a.x() - (n.y() * (yy - a.y()) + n.z() * (zz - a.z())) / n.x());
    }
    std::sort(xs.begin(), xs.end());
    const double eps = 1e-12 * box_.diagonal();
    const bool near_duplicates =
        std::adjacent_find(xs.begin(), xs.end(), [eps](double p, double q) { return q - p <= eps; }) != xs.end();
    if (xs.size() % 2 == 0 && !near_duplicates) break;  // a generic line: crossings pair up
  }
  if (xs.size() % 2 != 0) throw Error("a ray meets the mesh an odd number of times: the mesh is not closed");
  std::vector<std::pair<double, double>> out;
  for (std::size_t i = 0; i + 1 < xs.size(); i += 2) out.emplace_back(xs[i], xs[i + 1]);
  return out;
}

bool MeshOracle::inside(const Eigen::Vector3d& p) const {
  if ((p.array() < box_.lo.array()).any() || (p.array() > box_.hi.array()).any()) return false;
  for (const auto& [a, b] : inside_intervals_x(p.y(), p.z()))
    if (p.x() >= a && p.x() <= b) return true;
  return false;
}

double MeshOracle::signed_distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const {
  const auto q = impl_->tree.closest_point(K::Point_3(p.x(), p.y(), p.z()));
  const Eigen::Vector3d d = p - Eigen::Vector3d(q.x(), q.y(), q.z());
  const double dist = d.norm();
  const double sign = inside(p) ? 1.0 : -1.0;
  if (gradient) *gradient = dist > 0 ? Eigen::Vector3d(sign * d / dist) : Eigen::Vector3d::Zero();
  return sign * dist;
}

double total_length(const std::vector<std::pair<double, double>>& a) {
  double s = 0;
  for (const auto& [lo, hi] : a) s += hi - lo;
  return s;
}

double overlap_length(const std::vector<std::pair<double, double>>& a, const std::vector<std::pair<double, double>>& b) {
  double s = 0;
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    s += std::max(0.0, std::min(a[i].second, b[j].second) - std::max(a[i].first, b[j].first));
    (a[i].second < b[j].second ? i : j)++;
  }
  return s;
}

double max_protrusion(const MeshOracle& oracle, const std::vector<Sphere>& spheres) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const auto& s : spheres) worst = std::max(worst, s.radius - oracle.signed_distance(s.centre));
  return worst;
}

}  // namespace clumpkit::shape
