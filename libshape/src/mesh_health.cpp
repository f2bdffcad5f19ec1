#include "clumpkit/shape/mesh_health.hpp"

#include "cgal_mesh.hpp"
#include "disjoint_sets.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/mesh_properties.hpp"

#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include <fmt/format.h>

#include <map>
#include <numeric>

namespace clumpkit::shape {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;


}  // namespace

MeshHealth mesh_health(const Mesh& mesh) {
  MeshHealth h;
  h.vertices = mesh.vertices.size();
  h.faces = mesh.faces.size();
  h.signed_volume = signed_volume(mesh);

  // Edge use: for the undirected edge {a, b}, count faces and the net winding (+1 for a->b).
  struct EdgeUse { int faces = 0; int winding = 0; };
  std::map<std::pair<int, int>, EdgeUse> edges;
  DisjointSets sets(mesh.vertices.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& t = mesh.faces[f];
    const cgal::Point p0(mesh.corner(f, 0).x(), mesh.corner(f, 0).y(), mesh.corner(f, 0).z());
    const cgal::Point p1(mesh.corner(f, 1).x(), mesh.corner(f, 1).y(), mesh.corner(f, 1).z());
    const cgal::Point p2(mesh.corner(f, 2).x(), mesh.corner(f, 2).y(), mesh.corner(f, 2).z());
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || CGAL::collinear(p0, p1, p2)) ++h.degenerate_faces;
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (a == b) continue;
      auto& e = edges[{std::min(a, b), std::max(a, b)}];
      ++e.faces;
      e.winding += a < b ? 1 : -1;
      sets.join(a, b);
    }
  }
  for (const auto& [key, e] : edges) {
    if (e.faces == 1) ++h.border_edges;
    else if (e.faces > 2) ++h.non_manifold_edges;
    else if (e.winding != 0) ++h.misoriented_edges;
  }
  std::vector<char> root_seen(mesh.vertices.size(), 0);
  for (const auto& t : mesh.faces) {
    const auto r = sets.find(t[0]);
    if (!root_seen[r]) {
      root_seen[r] = 1;
      ++h.components;
    }
  }

  // Self-intersections on the oriented surface mesh (non-manifold vertices duplicated).
  if (h.degenerate_faces == 0 && !mesh.faces.empty()) {
    const cgal::SurfaceMesh sm = cgal::to_surface_mesh(cgal::to_soup(mesh));
    // Orienting duplicates non-manifold vertices; the copies touch and would be counted as
    // intersections, so such a mesh is reported as not checked.
    if (CGAL::is_triangle_mesh(sm) && sm.number_of_vertices() == mesh.vertices.size()) {
      std::vector<std::pair<cgal::SurfaceMesh::Face_index, cgal::SurfaceMesh::Face_index>> pairs;
      PMP::self_intersections(sm, std::back_inserter(pairs));
      h.self_intersecting_pairs = pairs.size();
      h.self_intersection_checked = true;
    }
  }
  return h;
}

std::vector<std::string> MeshHealth::problems() const {
  std::vector<std::string> p;
  if (faces == 0) p.push_back("the mesh has no faces");
  if (border_edges > 0)
    p.push_back(fmt::format("open: {} border edges (holes); run `clumpkit mesh repair`", border_edges));
  if (non_manifold_edges > 0)
    p.push_back(fmt::format("non-manifold: {} edges shared by more than two faces; run `clumpkit mesh repair`",
                            non_manifold_edges));
  if (misoriented_edges > 0)
    p.push_back(fmt::format("inconsistent orientation: {} edges between faces of opposite winding; "
                            "run `clumpkit mesh repair`", misoriented_edges));
  if (inverted()) p.push_back("inverted: the faces point inward (negative volume); run `clumpkit mesh repair`");
  if (degenerate_faces > 0)
    p.push_back(fmt::format("{} degenerate faces (zero area); run `clumpkit mesh repair`", degenerate_faces));
  if (self_intersecting())
    p.push_back(fmt::format("self-intersecting: {} pairs of faces cross; run `clumpkit mesh repair` (alpha wrap)",
                            self_intersecting_pairs));
  else if (!self_intersection_checked && faces > 0)
    p.push_back("self-intersections not checked (degenerate faces or non-manifold vertices first); run "
                "`clumpkit mesh repair`");
  return p;
}

void require_closed_solid(Mesh& mesh, const std::string& what, std::string* warning) {
  MeshHealth h = mesh_health(mesh);
  if (h.inverted()) {
    flip_orientation(mesh);
    h.signed_volume = -h.signed_volume;
    if (warning) *warning = fmt::format("{}: the faces pointed inward; orientation flipped", what);
  }
  if (!h.closed_solid()) {
    std::string list;
    for (const auto& s : h.problems()) list += "\n  - " + s;
    throw Error(fmt::format("{} is not a closed solid:{}", what, list));
  }
}

}  // namespace clumpkit::shape
