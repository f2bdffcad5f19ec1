#include "calibration_plots.hpp"

#include "report_format.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace clumpkit::study {
namespace {

using report::tick_step;

std::string svg_open(double W, double H, const std::string& title) {
  return fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" font-size=\"12\">\n"
                     "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"12\" y=\"18\" font-size=\"14\">{}</text>\n",
                     W, H, title);
}

// A blue (low) to red (high) ramp.
std::string colour(double f) {
  f = std::clamp(f, 0.0, 1.0);
  const int r = static_cast<int>(40 + 200 * f), g = static_cast<int>(90 + 110 * (1 - std::abs(2 * f - 1))), b = static_cast<int>(240 - 200 * f);
  return fmt::format("#{:02x}{:02x}{:02x}", r, g, b);
}

// Marching squares: the segments of the level z = c over a grid of values v[i][j] at (x_i, y_j).
std::vector<std::array<double, 4>> contour_segments(const std::vector<std::vector<double>>& v, const std::vector<double>& x,
                                                    const std::vector<double>& y, double c) {
  std::vector<std::array<double, 4>> out;
  const auto cross = [&](double xa, double ya, double za, double xb, double yb, double zb) {
    const double s = (c - za) / (zb - za);
    return std::array<double, 2>{xa + s * (xb - xa), ya + s * (yb - ya)};
  };
  for (std::size_t i = 0; i + 1 < x.size(); ++i)
    for (std::size_t j = 0; j + 1 < y.size(); ++j) {
      // Corners counter-clockwise: (i, j), (i+1, j), (i+1, j+1), (i, j+1); an edge is cut where the level lies between its ends.
      const double z[4] = {v[i][j], v[i + 1][j], v[i + 1][j + 1], v[i][j + 1]};
      const double px[4] = {x[i], x[i + 1], x[i + 1], x[i]}, py[4] = {y[j], y[j], y[j + 1], y[j + 1]};
      std::vector<std::array<double, 2>> pts;
      for (int e = 0; e < 4; ++e) {
        const int f = (e + 1) % 4;
        if ((z[e] < c) != (z[f] < c)) pts.push_back(cross(px[e], py[e], z[e], px[f], py[f], z[f]));
      }
      if (pts.size() == 2) out.push_back({pts[0][0], pts[0][1], pts[1][0], pts[1][1]});
      else if (pts.size() == 4) {  // a saddle: pair the cuts by the centre's side
        const double centre = 0.25 * (z[0] + z[1] + z[2] + z[3]);
        const bool keep = (centre < c) == (z[0] < c);
        out.push_back({pts[0][0], pts[0][1], pts[keep ? 3 : 1][0], pts[keep ? 3 : 1][1]});
        out.push_back({pts[2][0], pts[2][1], pts[keep ? 1 : 3][0], pts[keep ? 1 : 3][1]});
      }
    }
  return out;
}

}  // namespace

std::string contour_svg(const CalibrationResult& r, const Response& resp) {
  const double W = 560, H = 500, l = 70, rgt = 110, t = 40, b = 55, pw = W - l - rgt, ph = H - t - b;
  constexpr int n = 61;
  std::vector<double> u(n);
  for (int k = 0; k < n; ++k) u[k] = -1 + 2.0 * k / (n - 1);
  std::vector<std::vector<double>> v(n, std::vector<double>(n));
  double lo = INFINITY, hi = -INFINITY;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      std::vector<double> at = r.optimum_coded;
      at[0] = u[i], at[1] = u[j];
      v[i][j] = resp.surface.predict(at);
      lo = std::min(lo, v[i][j]), hi = std::max(hi, v[i][j]);
    }
  const auto X = [&](double c) { return l + (c + 1) / 2 * pw; };
  const auto Y = [&](double c) { return t + (1 - c) / 2 * ph; };
  const Factor& fx = r.factors[0];
  const Factor& fy = r.factors[1];
  std::string held;
  for (std::size_t k = 2; k < r.factors.size(); ++k) held += fmt::format("{}{} = {:.3g}", held.empty() ? "; " : ", ", r.factors[k].key, r.optimum[k]);
  std::string s = svg_open(W, H, fmt::format("{} ({}) from its quadratic surface{}", resp.name, resp.unit, held));
  const double span = std::max(hi - lo, 1e-12);
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j)
      s += fmt::format("<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\" fill=\"{}\"/>", X(u[i]), Y(u[j + 1]),
                       X(u[i + 1]) - X(u[i]) + 0.3, Y(u[j]) - Y(u[j + 1]) + 0.3,
                       colour((0.25 * (v[i][j] + v[i + 1][j] + v[i][j + 1] + v[i + 1][j + 1]) - lo) / span));
  s += "\n";
  const double step = tick_step(lo, hi);
  for (double c = std::ceil(lo / step) * step; c <= hi; c += step) {
    for (const auto& g : contour_segments(v, u, u, c))
      s += fmt::format("<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"#222\" stroke-width=\"0.7\"/>", X(g[0]), Y(g[1]), X(g[2]),
                       Y(g[3]));
    s += "\n";
  }
  // The measured level, thick and white-edged; said when the box never reaches it.
  const double m = resp.measured.mean;
  const auto measured = contour_segments(v, u, u, m);
  for (const auto& g : measured)
    s += fmt::format("<line x1=\"{0:.2f}\" y1=\"{1:.2f}\" x2=\"{2:.2f}\" y2=\"{3:.2f}\" stroke=\"white\" stroke-width=\"5\"/>"
                     "<line x1=\"{0:.2f}\" y1=\"{1:.2f}\" x2=\"{2:.2f}\" y2=\"{3:.2f}\" stroke=\"black\" stroke-width=\"2.5\"/>",
                     X(g[0]), Y(g[1]), X(g[2]), Y(g[3]));
  s += fmt::format("\n<text x=\"{}\" y=\"{}\">{}</text>\n", l, H - 8,
                   measured.empty() ? fmt::format("the measured {:.1f} {} is outside {:.1f}-{:.1f} everywhere in the box", m, resp.unit, lo, hi)
                                    : fmt::format("black line: the measured {:.1f} {}; contours every {:g}", m, resp.unit, step));
  for (const auto& run : r.runs)
    s += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4\" fill=\"{}\" stroke=\"black\"/>", X(run.coded[0]), Y(run.coded[1]),
                     run.pile.failed ? "none" : "white");
  s += fmt::format("\n<path d=\"M {0:.1f} {1:.1f} l 8 8 m -16 0 l 8 -8 m 0 0 l 8 -8 m -16 0 l 8 8\" stroke=\"black\" stroke-width=\"3\"/>"
                   "<text x=\"{2:.1f}\" y=\"{3:.1f}\">optimum</text>\n",
                   X(r.optimum_coded[0]), Y(r.optimum_coded[1]), X(r.optimum_coded[0]) + 10, Y(r.optimum_coded[1]) - 8);
  for (double c : {-1.0, 0.0, 1.0}) {
    s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{:.3g}</text>", X(c), t + ph + 16, fx.natural(c));
    s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">{:.3g}</text>", l - 6, Y(c) + 4, fy.natural(c));
  }
  s += fmt::format("\n<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{}</text>\n", l + pw / 2, t + ph + 34, fx.key);
  s += fmt::format("<text x=\"16\" y=\"{0:.1f}\" transform=\"rotate(-90 16 {0:.1f})\" text-anchor=\"middle\">{1}</text>\n", t + ph / 2, fy.key);
  // The colour key.
  for (int k = 0; k < 40; ++k)
    s += fmt::format("<rect x=\"{:.1f}\" y=\"{:.2f}\" width=\"18\" height=\"{:.2f}\" fill=\"{}\"/>", W - rgt + 20, t + ph * (1 - (k + 1) / 40.0), ph / 40 + 0.3,
                     colour((k + 0.5) / 40));
  s += fmt::format("\n<text x=\"{0:.1f}\" y=\"{1:.1f}\">{2:.1f}</text><text x=\"{0:.1f}\" y=\"{3:.1f}\">{4:.1f}</text>\n", W - rgt + 42, t + 10, hi,
                   t + ph, lo);
  return s + "</svg>\n";
}

std::string predicted_vs_simulated_svg(const CalibrationResult& r) {
  const double panel = 300, gap = 30, l = 60, t = 40, b = 50;
  const double W = l + r.responses.size() * (panel + gap), H = t + panel + b;
  std::string s = svg_open(W, H, "Simulated piles against their response surfaces' predictions (circles: design runs; square: the "
                                 "confirmation mean, 95 % CI)");
  for (std::size_t k = 0; k < r.responses.size(); ++k) {
    const Response& resp = r.responses[k];
    std::vector<std::array<double, 2>> pts;  // (predicted, simulated)
    for (std::size_t i = 0; i < r.runs.size() && i < resp.simulated.size(); ++i)
      if (std::isfinite(resp.simulated[i])) pts.push_back({resp.surface.predict(r.runs[i].coded), resp.simulated[i]});
    double lo = resp.measured.mean, hi = resp.measured.mean;
    for (const auto& p : pts) lo = std::min({lo, p[0], p[1]}), hi = std::max({hi, p[0], p[1]});
    if (std::isfinite(resp.confirmed.mean)) {
      const double h = std::isfinite(resp.confirmed.ci95) ? resp.confirmed.ci95 : 0;
      lo = std::min({lo, resp.confirmed.mean - h, resp.predicted}), hi = std::max({hi, resp.confirmed.mean + h, resp.predicted});
    }
    const double step = tick_step(lo, hi);
    lo = std::floor(lo / step) * step, hi = std::ceil(hi / step) * step;
    if (hi <= lo) hi = lo + step;
    const double x0 = l + k * (panel + gap);
    const auto X = [&](double v) { return x0 + (v - lo) / (hi - lo) * panel; };
    const auto Y = [&](double v) { return t + (hi - v) / (hi - lo) * panel; };
    s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#333\"/>", x0, t, panel, panel);
    s += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#888\" stroke-dasharray=\"4,3\"/>", X(lo), Y(lo), X(hi), Y(hi));
    s += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1}\" x2=\"{0:.1f}\" y2=\"{2}\" stroke=\"#c02020\"/><line x1=\"{3}\" y1=\"{4:.1f}\" x2=\"{5}\" "
                     "y2=\"{4:.1f}\" stroke=\"#c02020\"/>",
                     X(resp.measured.mean), t, t + panel, x0, Y(resp.measured.mean), x0 + panel);
    for (double v = lo; v <= hi + 1e-9 * step; v += step)
      s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{:g}</text><text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">{:g}</text>",
                       X(v), t + panel + 15, v, x0 - 4, Y(v) + 4, v);
    for (const auto& p : pts) s += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4\" fill=\"#1060c0\"/>", X(p[0]), Y(p[1]));
    if (std::isfinite(resp.confirmed.mean)) {
      s += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"9\" height=\"9\" fill=\"#208040\"/>", X(resp.predicted) - 4.5, Y(resp.confirmed.mean) - 4.5);
      if (std::isfinite(resp.confirmed.ci95))
        s += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#208040\" stroke-width=\"2\"/>", X(resp.predicted),
                         Y(resp.confirmed.mean - resp.confirmed.ci95), Y(resp.confirmed.mean + resp.confirmed.ci95));
    }
    s += fmt::format("\n<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{} predicted ({}); red: measured</text>\n", x0 + panel / 2, H - 12,
                     resp.name, resp.unit);
    if (k == 0)
      s += fmt::format("<text x=\"14\" y=\"{0:.1f}\" transform=\"rotate(-90 14 {0:.1f})\" text-anchor=\"middle\">simulated</text>\n", t + panel / 2);
  }
  return s + "</svg>\n";
}

}  // namespace clumpkit::study
