#include "clumpkit/shape/preview_svg.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>

namespace clumpkit::shape {
namespace {

struct View {
  int u, v;           // body axes shown horizontally and vertically
  int depth;          // the axis looked along
  const char* name;
};

// Edges where the mesh turns from facing the viewer to facing away: its outline in that view.
std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> silhouette(const Mesh& m, int depth) {
  std::map<std::pair<int, int>, std::vector<double>> facing;
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const Eigen::Vector3d n = (m.corner(f, 1) - m.corner(f, 0)).cross(m.corner(f, 2) - m.corner(f, 0));
    for (int k = 0; k < 3; ++k) {
      const int a = m.faces[f][k], b = m.faces[f][(k + 1) % 3];
      facing[{std::min(a, b), std::max(a, b)}].push_back(n[depth]);
    }
  }
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> out;
  for (const auto& [e, s] : facing)
    if (s.size() != 2 || (s[0] > 0) != (s[1] > 0)) out.emplace_back(m.vertices[e.first], m.vertices[e.second]);
  return out;
}

}  // namespace

std::string clump_preview_svg(const Clump& clump, const Mesh* mesh, const std::string& title) {
  const View views[] = {{0, 1, 2, "top (x-y)"}, {0, 2, 1, "front (x-z)"}, {1, 2, 0, "side (y-z)"}};
  Mesh body;
  if (mesh) body = transformed(*mesh, clump.rotation, clump.translation);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& s : clump.spheres) {
    lo = lo.cwiseMin(s.centre - Eigen::Vector3d::Constant(s.radius));
    hi = hi.cwiseMax(s.centre + Eigen::Vector3d::Constant(s.radius));
  }
  for (const auto& v : body.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const double span = (hi - lo).maxCoeff();
  const double px = 300.0 / span, pad = 20, panel = 300 + 2 * pad;
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<text x=\"10\" y=\"18\" font-family=\"sans-serif\" font-size=\"14\">{2}</text>\n",
      3 * panel, panel + 40, title);
  for (int p = 0; p < 3; ++p) {
    const View& v = views[p];
    const double ox = p * panel + pad, oy = 40 + pad;
    const auto X = [&](const Eigen::Vector3d& q) { return ox + (q[v.u] - lo[v.u]) * px; };
    const auto Y = [&](const Eigen::Vector3d& q) { return oy + 300 - (q[v.v] - lo[v.v]) * px; };
    svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-family=\"sans-serif\" font-size=\"12\">{}</text>\n", ox,
                       oy - 4, v.name);
    // Spheres far from the viewer first, so nearer ones are drawn on top.
    std::vector<const Sphere*> order;
    for (const auto& s : clump.spheres) order.push_back(&s);
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return a->centre[v.depth] < b->centre[v.depth]; });
    for (const Sphere* s : order)
      svg += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"{:.2f}\" fill=\"#4a90d9\" fill-opacity=\"0.35\" "
                         "stroke=\"#1f4e8c\" stroke-width=\"0.8\"/>\n",
                         X(s->centre), Y(s->centre), s->radius * px);
    if (mesh)
      for (const auto& [a, b] : silhouette(body, v.depth))
        svg += fmt::format("<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"black\" "
                           "stroke-width=\"1\"/>\n", X(a), Y(a), X(b), Y(b));
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace clumpkit::shape
