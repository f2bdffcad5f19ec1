// profile.svg: a side view of the final state through the front glass (as the laboratory's
// photographs show a pile), the surface profiles, the bins each fit used and its line.
#include "clumpkit/dem/piling/piling_readout.hpp"
#include "clumpkit/value_text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace clumpkit::dem {
namespace {

// The spheres (x, y, z, r) a side view through the front glass (y = 0) shows, back to front.
// Front to back, each sphere's disc is kept unless every cell of a grid (a third of the
// smallest radius wide, in the x-z plane) that it touches lies wholly inside a disc already
// kept; the cells wholly inside its own disc are then marked. A kept sphere can only be one
// that shows somewhere, so the picture is the one of all spheres (at `px` pixels per metre, a
// sphere drawn at least 0.3 px wide), drawn with a tenth or less of the circles in a large pile.
std::vector<Eigen::Vector4d> visible_from_front(std::vector<Eigen::Vector4d> spheres, double px) {
  if (spheres.empty()) return spheres;
  double r_min = INFINITY;
  Eigen::Vector2d lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
  for (const auto& q : spheres) {
    const double r = std::max(q[3], 0.3 / px);
    r_min = std::min(r_min, r);
    lo = lo.cwiseMin(Eigen::Vector2d(q[0] - r, q[2] - r)), hi = hi.cwiseMax(Eigen::Vector2d(q[0] + r, q[2] + r));
  }
  const double cell = r_min / 3;
  const long nx = static_cast<long>((hi.x() - lo.x()) / cell) + 1, nz = static_cast<long>((hi.y() - lo.y()) / cell) + 1;
  if (!(nx > 0 && nz > 0 && nx * nz <= 50'000'000)) return spheres;  // a degenerate or vast view: draw them all
  std::vector<char> covered(static_cast<std::size_t>(nx * nz), 0);
  std::stable_sort(spheres.begin(), spheres.end(), [](const auto& a, const auto& b) { return a[1] < b[1]; });
  std::vector<Eigen::Vector4d> kept;
  for (const auto& q : spheres) {
    const double r = std::max(q[3], 0.3 / px), cx = q[0] - lo.x(), cz = q[2] - lo.y();
    const long i0 = std::max(0L, static_cast<long>((cx - r) / cell)), i1 = std::min(nx - 1, static_cast<long>((cx + r) / cell));
    const long k0 = std::max(0L, static_cast<long>((cz - r) / cell)), k1 = std::min(nz - 1, static_cast<long>((cz + r) / cell));
    bool hidden = true;
    for (long k = k0; k <= k1 && hidden; ++k)
      for (long i = i0; i <= i1 && hidden; ++i) hidden = covered[static_cast<std::size_t>(k * nx + i)];
    if (hidden) continue;
    kept.push_back(q);
    for (long k = k0; k <= k1; ++k)
      for (long i = i0; i <= i1; ++i) {
        // The cell's corner farthest from the centre inside the disc: the whole cell is.
        const double dx = std::max(std::abs(i * cell - cx), std::abs((i + 1) * cell - cx));
        const double dz = std::max(std::abs(k * cell - cz), std::abs((k + 1) * cell - cz));
        if (dx * dx + dz * dz <= r * r) covered[static_cast<std::size_t>(k * nx + i)] = 1;
      }
  }
  std::reverse(kept.begin(), kept.end());  // back to front
  return kept;
}

}  // namespace

std::string repose_svg(const ReposeResult& r, const PilingConfig& c) {
  const double px = 700 / c.L(), margin = 40;
  const double Hpx = c.H() * px;
  const auto X = [&](double x) { return margin + x * px; };
  const auto Z = [&](double z) { return margin + Hpx - z * px; };
  std::string s = fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" "
                              "font-family=\"sans-serif\" font-size=\"13\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
                              2 * margin + 700, 2 * margin + Hpx + 30);
  // The seeds, back to front (larger y first), so the front layer is what one sees; the ones
  // wholly hidden behind nearer ones are left out (visible_from_front).
  s += "<g fill=\"#e3cf9a\" stroke=\"#8a6d2a\" stroke-width=\"0.4\">\n";
  for (const auto& q : visible_from_front(r.final_spheres, px))
    s += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{:.2f}\"/>", X(q[0]), Z(q[2]), std::max(0.3, q[3] * px));
  s += "\n</g>\n";
  s += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"none\" stroke=\"#333\"/>\n", X(0),
                   Z(c.H()), 700.0, Hpx);
  const double z = c.divider(), a = c.plate();
  for (auto [x0, x1] : {std::pair{0.0, a}, std::pair{c.L() - a, c.L()}})
    s += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#555\" stroke-width=\"3\"/>\n", X(x0),
                     Z(z), X(x1), Z(z));
  // The surfaces, broken where a bin is empty (the opening).
  const double gap = 1.5 * (r.upper_profile.size() > 1 ? r.upper_profile[1].x - r.upper_profile[0].x : 1.0);
  for (const auto* prof : {&r.upper_profile, &r.lower_profile}) {
    std::string pts;
    const auto flush = [&] {
      if (!pts.empty()) s += "<polyline points=\"" + pts + "\" fill=\"none\" stroke=\"#6a5010\" stroke-width=\"1.2\"/>\n";
      pts.clear();
    };
    for (std::size_t k = 0; k < prof->size(); ++k) {
      if (k > 0 && (*prof)[k].x - (*prof)[k - 1].x > gap) flush();
      pts += fmt::format("{:.1f},{:.1f} ", X((*prof)[k].x), Z((*prof)[k].z));
    }
    flush();
  }
  const auto line = [&](const SlopeFit& f, const char* colour) {
    if (!std::isfinite(f.angle_deg) || f.used.empty()) return;
    for (const auto& p : f.used)
      s += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"4\" height=\"4\" fill=\"{}\"/>", X(p.x) - 2, Z(p.z) - 2, colour);
    const double x0 = f.x_from, x1 = f.x_to;
    s += fmt::format("\n<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"2\"/>\n", X(x0),
                     Z(f.intercept + f.slope * x0), X(x1), Z(f.intercept + f.slope * x1), colour);
    s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" fill=\"{}\">{:.1f} ± {:.1f}°</text>\n", X(0.5 * (x0 + x1)),
                     Z(f.intercept + f.slope * 0.5 * (x0 + x1)) - 10, colour, f.angle_deg, f.angle_se_deg);
  };
  line(r.internal.left, "#1060c0");
  line(r.internal.right, "#1060c0");
  line(r.external.left, "#c02020");
  line(r.external.right, "#c02020");
  s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\">internal {} (blue), external {} (red), fitted bins marked; {} seeds, "
                   "box {:.0f} x {:.0f} x {:.0f} mm (scale {:g})</text>\n",
                   margin, 2 * margin + Hpx + 10, value_or_none(r.internal.mean_deg()), value_or_none(r.external.mean_deg()), r.particles, c.L() * 1e3,
                   c.H() * 1e3, c.W() * 1e3, c.scale);
  return s + "</svg>\n";
}

}  // namespace clumpkit::dem
