#include "clumpkit/shape/fit_ladder.hpp"

#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump_metrics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace clumpkit::shape {

LadderRow ladder_row(const ClumpDocument& doc, double fit_seconds) {
  if (!doc.metrics) throw Error("a ladder row needs the clump's metrics against its mesh");
  LadderRow r;
  r.spheres = static_cast<int>(doc.clump.spheres.size());
  r.precision = doc.metrics->precision;
  r.inertia_error = (Eigen::Vector3d::Ones() - doc.metrics->inertia_ratio_mass_matched).cwiseAbs().maxCoeff();
  r.time_step = rayleigh_time_step(doc.clump.min_radius(), doc.clump.density, doc.material.shear_modulus, doc.material.poisson_ratio);
  r.fit_seconds = fit_seconds;
  return r;
}

std::string ladder_csv(const std::vector<LadderRow>& rows) {
  std::string s = "spheres,precision,inertia_error,time_step_s,fit_seconds,note\n";
  for (const auto& r : rows) {
    if (r.precision > 0)
      s += fmt::format("{},{:.6f},{:.6f},{:.6g},{:.3f},{}\n", r.spheres, r.precision, r.inertia_error, r.time_step, r.fit_seconds, r.note);
    else
      s += fmt::format("{},,,,{:.3f},\"{}\"\n", r.spheres, r.fit_seconds, r.note);
  }
  return s;
}

std::string ladder_svg(const std::vector<LadderRow>& rows, const std::string& title) {
  std::vector<LadderRow> fitted;
  for (const auto& r : rows)
    if (r.precision > 0) fitted.push_back(r);
  std::sort(fitted.begin(), fitted.end(), [](const auto& a, const auto& b) { return a.spheres < b.spheres; });
  constexpr double W = 760, H = 360, left = 60, right = 70, top = 40, bottom = 50;
  const double pw = W - left - right, ph = H - top - bottom;
  std::string s = fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" "
                              "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
                              "<text x=\"10\" y=\"20\" font-size=\"14\">{}</text>\n",
                              W, H, W, H, title);
  if (fitted.empty()) return s + "<text x=\"60\" y=\"180\">no count fitted</text>\n</svg>\n";
  // N on a log axis (the ladder is geometric), precision and inertia error 0-1 on the left, the
  // time step on the right from 0 to its largest.
  const double n0 = fitted.front().spheres, n1 = std::max(fitted.back().spheres, fitted.front().spheres + 1);
  const auto X = [&](double n) { return left + pw * std::log(n / n0) / std::log(n1 / n0); };
  const auto Y = [&](double v) { return top + ph * (1 - std::clamp(v, 0.0, 1.0)); };
  double dt_max = 0;
  for (const auto& r : fitted) dt_max = std::max(dt_max, r.time_step);
  const auto Yt = [&](double dt) { return top + ph * (1 - dt / dt_max); };
  s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#888\"/>\n", left, top, pw, ph);
  for (double v = 0; v <= 1.0001; v += 0.2)
    s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">{:.1f}</text>\n", left - 6, Y(v) + 4, v);
  for (int k = 0; k <= 4; ++k)
    s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\">{:.2g} µs</text>\n", left + pw + 6, Yt(dt_max * k / 4) + 4, dt_max * k / 4 * 1e6);
  double last_label = -1e9;  // N labels at least 22 px apart (the ladder's bisection packs counts together)
  for (std::size_t k = 0; k < fitted.size(); ++k) {
    const double x = X(fitted[k].spheres);
    if (x - last_label < 22 && k + 1 != fitted.size()) continue;
    s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{}</text>\n", x, top + ph + 16, fitted[k].spheres);
    last_label = x;
  }
  s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">spheres N</text>\n", left + pw / 2, H - 12);
  const auto series = [&](auto y, const char* colour, const char* dash) {
    std::string pts;
    for (const auto& r : fitted) pts += fmt::format("{:.1f},{:.1f} ", X(r.spheres), y(r));
    std::string out = fmt::format("<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"{}/>\n", pts, colour,
                                  *dash ? fmt::format(" stroke-dasharray=\"{}\"", dash) : std::string());
    for (const auto& r : fitted)
      out += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3\" fill=\"{}\"/>\n", X(r.spheres), y(r), colour);
    return out;
  };
  s += series([&](const LadderRow& r) { return Y(r.precision); }, "#1f4e8c", "");
  s += series([&](const LadderRow& r) { return Y(r.inertia_error); }, "#c02020", "");
  s += series([&](const LadderRow& r) { return Yt(r.time_step); }, "#2a8a2a", "6 4");
  for (const auto& r : fitted)
    if (r.note == "chosen")
      s += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"7\" fill=\"none\" stroke=\"black\"/>\n", X(r.spheres), Y(r.precision));
  s += fmt::format("<text x=\"{}\" y=\"{}\" fill=\"#1f4e8c\">precision</text><text x=\"{}\" y=\"{}\" fill=\"#c02020\">inertia error "
                   "(worst axis, mass-matched)</text><text x=\"{}\" y=\"{}\" fill=\"#2a8a2a\">time step (right axis)</text>\n",
                   left + 10, top - 8, left + 100, top - 8, left + 390, top - 8);
  return s + "</svg>\n";
}

}  // namespace clumpkit::shape
