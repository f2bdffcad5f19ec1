#include "surface_samples.hpp"

#include <algorithm>

namespace clumpkit::shape {

std::vector<Eigen::Vector3d> surface_samples(const Mesh& mesh, int count, Random& rng) {
  std::vector<double> cumulative;  // running sum of twice the face areas
  cumulative.reserve(mesh.faces.size());
  double acc = 0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    acc += (mesh.corner(f, 1) - mesh.corner(f, 0)).cross(mesh.corner(f, 2) - mesh.corner(f, 0)).norm();
    cumulative.push_back(acc);
  }
  std::vector<Eigen::Vector3d> out;
  out.reserve(count);
  for (int s = 0; s < count; ++s) {
    const std::size_t f = std::min<std::size_t>(
        std::lower_bound(cumulative.begin(), cumulative.end(), rng.uniform() * acc) - cumulative.begin(),
        mesh.faces.size() - 1);
    double a = rng.uniform(), b = rng.uniform();
    if (a + b > 1) a = 1 - a, b = 1 - b;
    out.push_back(mesh.corner(f, 0) + a * (mesh.corner(f, 1) - mesh.corner(f, 0)) +
                  b * (mesh.corner(f, 2) - mesh.corner(f, 0)));
  }
  return out;
}

}  // namespace clumpkit::shape
