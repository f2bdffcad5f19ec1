#include "cgal_mesh.hpp"

#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>

namespace clumpkit::shape::cgal {

namespace PMP = CGAL::Polygon_mesh_processing;

Soup to_soup(const Mesh& mesh) {
  Soup s;
  s.points.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) s.points.emplace_back(v.x(), v.y(), v.z());
  for (const auto& f : mesh.faces)
    s.triangles.push_back({static_cast<std::size_t>(f[0]), static_cast<std::size_t>(f[1]), static_cast<std::size_t>(f[2])});
  return s;
}

Mesh from_surface_mesh(const SurfaceMesh& sm) {
  Mesh m;
  std::vector<int> index(sm.num_vertices() + sm.number_of_removed_vertices(), -1);
  for (auto v : sm.vertices()) {
    index[v.idx()] = static_cast<int>(m.vertices.size());
    const Point& p = sm.point(v);
    m.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  for (auto f : sm.faces()) {
    std::array<int, 3> tri{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm))
      if (k < 3) tri[k++] = index[v.idx()];
    m.faces.push_back(tri);
  }
  return m;
}

SurfaceMesh to_surface_mesh(Soup soup) {
  PMP::orient_polygon_soup(soup.points, soup.triangles);
  SurfaceMesh sm;
  PMP::polygon_soup_to_polygon_mesh(soup.points, soup.triangles, sm);
  return sm;
}

}  // namespace clumpkit::shape::cgal
