#include "clumpkit/shape/mesh_repair.hpp"

#include "cgal_mesh.hpp"
#include "disjoint_sets.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/mesh_properties.hpp"
#include "clumpkit/shape/mesh_split.hpp"

#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/repair.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/stitch_borders.h>
#include <CGAL/alpha_wrap_3.h>

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <map>

namespace clumpkit::shape {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;

constexpr double max_wrap_ratio = 1000;    // diagonal / alpha: about 1e6 wrap triangles
constexpr double max_offset_ratio = 1e5;   // diagonal / offset

// Merges vertices within `tol` of each other (grid hashing, first vertex kept).
Mesh welded(const Mesh& mesh, double tol) {
  if (tol <= 0) return mesh;
  std::map<std::array<long long, 3>, std::vector<int>> cells;
  Mesh out;
  out.faces = mesh.faces;
  std::vector<int> remap(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& v = mesh.vertices[i];
    const std::array<long long, 3> c{static_cast<long long>(std::floor(v.x() / tol)),
                                     static_cast<long long>(std::floor(v.y() / tol)),
                                     static_cast<long long>(std::floor(v.z() / tol))};
    int found = -1;
    for (int dx = -1; dx <= 1 && found < 0; ++dx)
      for (int dy = -1; dy <= 1 && found < 0; ++dy)
        for (int dz = -1; dz <= 1 && found < 0; ++dz) {
          auto it = cells.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == cells.end()) continue;
          for (int j : it->second)
            if ((out.vertices[j] - v).norm() <= tol) { found = j; break; }
        }
    if (found < 0) {
      found = static_cast<int>(out.vertices.size());
      out.vertices.push_back(v);
      cells[c].push_back(found);
    }
    remap[i] = found;
  }
  for (auto& f : out.faces)
    for (int& k : f) k = remap[k];
  return out;
}

// The largest bounding-box diagonal of a loop of border edges (a hole), 0 when closed.
double largest_hole(const Mesh& mesh) {
  std::map<std::pair<int, int>, int> uses;
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k) ++uses[{std::min(f[k], f[(k + 1) % 3]), std::max(f[k], f[(k + 1) % 3])}];
  DisjointSets sets(mesh.vertices.size());
  std::vector<char> on_border(mesh.vertices.size(), 0);
  for (const auto& [e, n] : uses)
    if (n == 1) {
      sets.join(e.first, e.second);
      on_border[e.first] = on_border[e.second] = 1;
    }
  std::map<int, Bounds> loops;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!on_border[i]) continue;
    auto [it, fresh] = loops.try_emplace(sets.find(static_cast<int>(i)), Bounds{mesh.vertices[i], mesh.vertices[i]});
    if (!fresh) {
      it->second.lo = it->second.lo.cwiseMin(mesh.vertices[i]);
      it->second.hi = it->second.hi.cwiseMax(mesh.vertices[i]);
    }
  }
  double largest = 0;
  for (const auto& [r, b] : loops) largest = std::max(largest, b.diagonal());
  return largest;
}

// Faces whose corners welding has merged (two indices equal).
std::size_t collapsed_faces(const Mesh& mesh) {
  std::size_t n = 0;
  for (const auto& f : mesh.faces) n += f[0] == f[1] || f[1] == f[2] || f[0] == f[2];
  return n;
}

double shortest_edge(const Mesh& mesh) {
  double e = std::numeric_limits<double>::infinity();
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      const double l = (mesh.vertices[static_cast<std::size_t>(f[k])] - mesh.vertices[static_cast<std::size_t>(f[(k + 1) % 3])]).norm();
      if (l > 0) e = std::min(e, l);
    }
  return e;
}

// Bounds before any work: finite, non-negative, and a wrap whose size the machine can hold
// (the wrap's surface has about (diagonal / alpha)^2 triangles).
void check_repair_options(const RepairOptions& o, double diag) {
  const auto finite_non_negative = [](double x, const char* what) {
    if (!std::isfinite(x) || x < 0) throw Error(fmt::format("{} must be a finite distance >= 0 (got {})", what, x));
  };
  finite_non_negative(o.weld_tolerance, "the weld distance");
  finite_non_negative(o.alpha, "the alpha-wrap radius");
  finite_non_negative(o.offset, "the alpha-wrap offset");
  if (o.alpha > 0 && o.alpha < diag / max_wrap_ratio)
    throw Error(fmt::format("the alpha-wrap radius {:g} m is below the mesh's diagonal / {:.0f} ({:g} m): "
                            "the wrap would need about {:.0e} triangles; use {:g} m or more (in the mesh's units)",
                            o.alpha, max_wrap_ratio, diag / max_wrap_ratio, std::pow(diag / o.alpha, 2),
                            diag / max_wrap_ratio));
  if (o.offset > 0 && o.offset < diag / max_offset_ratio)
    throw Error(fmt::format("the alpha-wrap offset {:g} m is below the mesh's diagonal / {:.0e} ({:g} m), "
                            "finer than the wrap can resolve; use {:g} m or more (in the mesh's units)",
                            o.offset, max_offset_ratio, diag / max_offset_ratio, diag / max_offset_ratio));
}

// Refuses a result whose volume or area moved past the limits: the repair changed the shape,
// not just its defects.
void check_change(const RepairReport& rep, const RepairOptions& o) {
  if (o.force) return;
  const double v0 = std::abs(rep.volume_before);
  const double dv = v0 > 0 ? rep.volume_after / v0 - 1 : 0;
  const double da = rep.area_before > 0 ? rep.area_after / rep.area_before - 1 : 0;
  const bool volume_moved = rep.before.consistently_oriented() && std::abs(dv) > o.max_volume_change;
  if (!volume_moved && std::abs(da) <= o.max_area_change) return;
  std::string cause;
  if (rep.wrapped && dv < 0 && da > 0)
    cause = fmt::format("the wrap (alpha {:g} m) went in through the holes and wrapped both sides of the surface, a thin "
                        "double-sided shell: use a larger alpha-wrap radius (wider than the holes)", rep.alpha);
  else if (rep.wrapped && dv > 0)
    cause = fmt::format("the wrap (alpha {:g} m) bridged the shape's concavities: use a smaller --alpha", rep.alpha);
  else
    cause = "if the input's volume counts overlapping parts twice (a self-intersecting mesh) or its area counts duplicate "
            "faces, the change is the repair's: check the result";
  throw Error(fmt::format("the repair changed the shape, not only its defects: volume {:g} -> {:g} m^3 ({:+.1f} %, limit "
                          "{:.0f} %), area {:g} -> {:g} m^2 ({:+.1f} %, limit {:.0f} %); {}; nothing written (forcing "
                          "writes it anyway)",
                          v0, rep.volume_after, 100 * dv, 100 * o.max_volume_change, rep.area_before,
                          rep.area_after, 100 * da, 100 * o.max_area_change, cause));
}

}  // namespace

Mesh repair_mesh(const Mesh& input, const RepairOptions& options, RepairReport* report) {
  RepairReport local;
  RepairReport& rep = report ? *report : local;
  rep = RepairReport{};
  rep.before = mesh_health(input);
  rep.volume_before = enclosed_volume(input);
  rep.area_before = surface_area(input);
  const double diag = bounds(input).diagonal();
  if (!(diag > 0)) throw Error("cannot repair a mesh whose vertices all coincide");
  check_repair_options(options, diag);

  Mesh mesh = welded(input, options.weld_tolerance);
  if (const auto collapsed = collapsed_faces(mesh); collapsed > 0)
    throw Error(fmt::format("the weld distance {:g} m joins both ends of an edge in {} faces (shortest edge "
                            "{:g} m): it would collapse the mesh, not close its cracks; use a weld distance below the "
                            "shortest edge",
                            options.weld_tolerance, collapsed, shortest_edge(input)));
  if (mesh.vertices.size() != input.vertices.size())
    rep.actions.push_back(fmt::format("welded {} vertices within {:g} m",
                                      input.vertices.size() - mesh.vertices.size(), options.weld_tolerance));

  // Soup level: merge duplicate points, drop degenerate and duplicate faces.
  cgal::Soup soup = cgal::to_soup(mesh);
  const std::size_t faces_in = soup.triangles.size();
  PMP::repair_polygon_soup(soup.points, soup.triangles);
  if (soup.triangles.size() != faces_in)
    rep.actions.push_back(fmt::format("dropped {} degenerate or duplicate faces", faces_in - soup.triangles.size()));
  if (soup.triangles.empty()) throw Error("nothing is left of the mesh after dropping degenerate faces");

  cgal::SurfaceMesh sm = cgal::to_surface_mesh(soup);
  const auto stitched = PMP::stitch_borders(sm);
  if (stitched > 0) rep.actions.push_back(fmt::format("stitched {} border halfedge pairs", stitched));
  const auto removed = PMP::remove_isolated_vertices(sm);
  if (removed > 0) rep.actions.push_back(fmt::format("removed {} isolated vertices", removed));
  sm.collect_garbage();
  if (CGAL::is_closed(sm)) {
    const double v0 = signed_volume(cgal::from_surface_mesh(sm));
    PMP::orient_to_bound_a_volume(sm);
    mesh = cgal::from_surface_mesh(sm);
    if (signed_volume(mesh) * v0 < 0 || rep.before.misoriented_edges > 0)
      rep.actions.push_back("oriented the faces outward");
  } else {
    mesh = cgal::from_surface_mesh(sm);
  }

  MeshHealth h = mesh_health(mesh);
  if (!h.closed_solid() && options.allow_wrap) {
    // Default alpha: fine (diagonal/100) but wider than every hole, so the wrap closes holes
    // instead of entering them.
    rep.alpha = options.alpha > 0 ? options.alpha : std::max(diag / 100.0, 1.5 * largest_hole(mesh));
    rep.offset = options.offset > 0 ? options.offset : diag / 3000.0;
    cgal::Soup s = cgal::to_soup(input);
    cgal::SurfaceMesh wrap;
    CGAL::alpha_wrap_3(s.points, s.triangles, rep.alpha, rep.offset, wrap);
    mesh = cgal::from_surface_mesh(wrap);
    rep.wrapped = true;
    rep.actions.push_back(fmt::format("alpha-wrapped (alpha {:g} m, offset {:g} m) because the mesh stayed {}",
                                      rep.alpha, rep.offset, h.watertight() ? "self-intersecting" : "open"));
    h = mesh_health(mesh);
    // A wrap of an open sheet is a skin 2 x offset thick around it: a wafer, not the seed's solid.
    if (std::abs(h.signed_volume) <= 4 * rep.offset * surface_area(input))
      throw Error(fmt::format("the mesh is an open sheet, not the surface of a solid (the wrap around it has the "
                              "volume of a {:g} m skin over its {:g} m^2); nothing encloses a volume to repair: "
                              "export the closed surface of the seed",
                              2 * rep.offset, surface_area(input)));
  }
  rep.after = h;
  rep.volume_after = h.watertight() ? h.signed_volume : enclosed_volume(mesh);
  rep.area_after = surface_area(mesh);
  if (h.closed_solid()) check_change(rep, options);  // an open result is refused by the caller
  return mesh;
}

}  // namespace clumpkit::shape
