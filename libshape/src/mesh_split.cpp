#include "clumpkit/shape/mesh_split.hpp"

#include "clumpkit/shape/mesh_properties.hpp"
#include "disjoint_sets.hpp"
#include "mesh_oracle.hpp"

#include <algorithm>
#include <map>
#include <memory>

namespace clumpkit::shape {
namespace {

// The faces of each vertex-connected shell, as meshes of their own (vertices re-indexed).
std::vector<Mesh> shells(const Mesh& mesh) {
  DisjointSets sets(mesh.vertices.size());
  for (const auto& f : mesh.faces) sets.join(f[0], f[1]), sets.join(f[1], f[2]);
  std::map<int, std::size_t> shell_of_root;
  std::vector<Mesh> out;
  std::vector<std::map<int, int>> index;
  for (const auto& f : mesh.faces) {
    const auto [it, fresh] = shell_of_root.try_emplace(sets.find(f[0]), out.size());
    if (fresh) out.emplace_back(), index.emplace_back();
    Mesh& m = out[it->second];
    std::array<int, 3> g{};
    for (int k = 0; k < 3; ++k) {
      const auto [v, added] = index[it->second].try_emplace(f[k], static_cast<int>(m.vertices.size()));
      if (added) m.vertices.push_back(mesh.vertices[static_cast<std::size_t>(f[k])]);
      g[k] = v->second;
    }
    m.faces.push_back(g);
  }
  return out;
}

void append(Mesh& to, const Mesh& from) {
  const int base = static_cast<int>(to.vertices.size());
  to.vertices.insert(to.vertices.end(), from.vertices.begin(), from.vertices.end());
  for (const auto& f : from.faces) to.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
}

}  // namespace

std::vector<Mesh> split_solids(const Mesh& mesh) {
  std::vector<Mesh> pieces = shells(mesh);
  if (pieces.size() <= 1) return pieces;
  std::vector<double> volume;
  for (const auto& p : pieces) volume.push_back(signed_volume(p));
  std::vector<std::size_t> solids, cavities;
  for (std::size_t i = 0; i < pieces.size(); ++i) (volume[i] > 0 ? solids : cavities).push_back(i);
  std::sort(solids.begin(), solids.end(), [&](std::size_t a, std::size_t b) { return volume[a] > volume[b]; });
  std::vector<Mesh> out;
  for (std::size_t s : solids) out.push_back(pieces[s]);
  // Each cavity joins the smallest solid that holds its first vertex (solids are sorted
  // largest first, so the last one found is the smallest).
  std::vector<std::unique_ptr<MeshOracle>> oracles;
  for (std::size_t s : solids) oracles.push_back(std::make_unique<MeshOracle>(pieces[s]));
  for (std::size_t c : cavities) {
    std::size_t home = out.size();
    for (std::size_t k = 0; k < solids.size(); ++k)
      if (oracles[k]->inside(pieces[c].vertices.front())) home = k;
    if (home == out.size()) out.push_back(pieces[c]);  // an inward shell in nothing: a piece of its own
    else append(out[home], pieces[c]);
  }
  return out;
}

Mesh closed_by_fans(const Mesh& mesh) {
  // Directed edges a->b whose reverse b->a no face has: the border, closed by the triangles
  // (b, a, apex), apex the centroid of the border's vertices. With one apex the closed volume is
  // the signed volume about the apex: the exact fan of a single hole, and the exact volume of a
  // surface that is closed but not welded (each face its own "hole").
  std::map<std::pair<int, int>, int> directed;
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k) ++directed[{f[k], f[(k + 1) % 3]}];
  std::vector<std::pair<int, int>> border;
  for (const auto& [e, n] : directed)
    if (!directed.count({e.second, e.first})) border.push_back(e);
  if (border.empty()) return mesh;
  std::vector<char> counted(mesh.vertices.size(), 0);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (const auto& [a, b] : border)
    for (int v : {a, b})
      if (!counted[static_cast<std::size_t>(v)]) {
        counted[static_cast<std::size_t>(v)] = 1;
        sum += mesh.vertices[static_cast<std::size_t>(v)], ++n;
      }
  Mesh out = mesh;
  const int apex = static_cast<int>(out.vertices.size());
  out.vertices.push_back(sum / n);
  for (const auto& [a, b] : border) out.faces.push_back({b, a, apex});
  return out;
}

double enclosed_volume(const Mesh& mesh) { return signed_volume(closed_by_fans(mesh)); }

}  // namespace clumpkit::shape
