#include "study_report.hpp"

#include "clumpkit/atomic_file.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace clumpkit::cli {
namespace {

Spread spread(const std::vector<double>& v) {
  std::vector<double> x;
  for (double a : v)
    if (std::isfinite(a)) x.push_back(a);
  Spread s;
  s.count = static_cast<int>(x.size()), s.of = static_cast<int>(v.size());
  if (x.empty()) return s;
  s.mean = 0;
  for (double a : x) s.mean += a / x.size();
  double ss = 0;
  for (double a : x) ss += (a - s.mean) * (a - s.mean);
  s.sd = x.size() > 1 ? std::sqrt(ss / (x.size() - 1)) : 0;
  return s;
}

// "mean ± sd", with "(k of n)" when some piles gave no value.
std::string pm(const Spread& s) {
  if (!std::isfinite(s.mean)) return "—";
  return fmt::format("{:.1f} ± {:.1f}{}", s.mean, s.sd, s.count < s.of ? fmt::format(" ({} of {})", s.count, s.of) : "");
}

// A line plot of y(N) per series, with horizontal reference lines.
std::string plot_svg(const std::string& title, const std::string& ylabel, const std::vector<int>& n,
                     const std::vector<std::pair<std::string, std::vector<Spread>>>& series,
                     const std::vector<std::pair<std::string, double>>& refs) {
  const char* colours[] = {"#1060c0", "#c02020", "#208040"};
  const double W = 560, H = 340, l = 60, r = 20, t = 30, b = 45;
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& [name, v] : series)
    for (const auto& s : v)
      if (std::isfinite(s.mean)) lo = std::min(lo, s.mean - s.sd), hi = std::max(hi, s.mean + s.sd);
  for (const auto& [name, y] : refs) lo = std::min(lo, y), hi = std::max(hi, y);
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  const double pad = 0.1 * (hi - lo) + 1e-9;
  lo -= pad, hi += pad;
  const double n0 = n.front() - 1, n1 = n.back() + 1;
  const auto X = [&](double x) { return l + (x - n0) / (n1 - n0) * (W - l - r); };
  const auto Y = [&](double y) { return t + (hi - y) / (hi - lo) * (H - t - b); };
  std::string s = fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" "
                              "font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
                              "<text x=\"{}\" y=\"18\" font-size=\"14\">{}</text>\n",
                              W, H, l, title);
  s += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#333\"/><line x1=\"{0}\" y1=\"{2}\" x2=\"{3}\" "
                   "y2=\"{2}\" stroke=\"#333\"/>\n",
                   l, t, H - b, W - r);
  for (int k = 0; k <= 4; ++k) {
    const double y = lo + k * (hi - lo) / 4;
    s += fmt::format("<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{:.3g}</text>\n", l - 5, Y(y) + 4, y);
  }
  for (int x : n) s += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", X(x), H - b + 16, x);
  s += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">spheres per clump</text>\n", 0.5 * (l + W - r), H - 8);
  s += fmt::format("<text x=\"14\" y=\"{:.1f}\" transform=\"rotate(-90 14 {:.1f})\" text-anchor=\"middle\">{}</text>\n",
                   0.5 * (t + H - b), 0.5 * (t + H - b), ylabel);
  for (std::size_t k = 0; k < refs.size(); ++k)
    s += fmt::format("<line x1=\"{}\" y1=\"{:.1f}\" x2=\"{}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-dasharray=\"5,4\"/><text x=\"{}\" "
                     "y=\"{:.1f}\" fill=\"{}\">{}</text>\n",
                     l, Y(refs[k].second), W - r, Y(refs[k].second), colours[k % 3], l + 6, Y(refs[k].second) - 4, colours[k % 3],
                     refs[k].first);
  for (std::size_t k = 0; k < series.size(); ++k) {
    std::string pts;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const Spread& p = series[k].second[i];
      if (!std::isfinite(p.mean)) continue;
      pts += fmt::format("{:.1f},{:.1f} ", X(n[i]), Y(p.mean));
      s += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3.5\" fill=\"{}\"/>", X(n[i]), Y(p.mean), colours[k % 3]);
      if (p.sd > 0)
        s += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"{3}\"/>", X(n[i]),
                         Y(p.mean - p.sd), Y(p.mean + p.sd), colours[k % 3]);
    }
    s += fmt::format("\n<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"/>\n", pts, colours[k % 3]);
    s += fmt::format("<text x=\"{}\" y=\"{}\" fill=\"{}\">{}</text>\n", W - r - 150, H - b - 10 - 16 * (series.size() - 1 - k),
                     colours[k % 3], series[k].first);
  }
  return s + "</svg>\n";
}

}  // namespace

StudySummary summarise(const StudyInput& in, const std::vector<StudyRow>& rows) {
  StudySummary s;
  double best = INFINITY;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::vector<double> a, b, rho;
    double wall = 0;
    for (const auto& p : rows[i].piles)
      a.push_back(p.internal.mean_deg()), b.push_back(p.external.mean_deg()), rho.push_back(p.bulk_density), wall += p.wall_seconds;
    s.internal.push_back(spread(a));
    s.external.push_back(spread(b));
    s.bulk.push_back(spread(rho));
    s.wall_seconds.push_back(wall);
    const double di = std::abs(s.internal.back().mean - in.measured_internal);
    const double de = std::abs(s.external.back().mean - in.measured_external);
    const double worst = std::isfinite(di) && std::isfinite(de) ? std::max(di, de) : INFINITY;
    if (worst <= in.tolerance && !s.within_tolerance) s.within_tolerance = true, s.chosen = static_cast<int>(i);
    if (!s.within_tolerance && worst < best) best = worst, s.chosen = static_cast<int>(i);
  }
  if (s.chosen < 0) {
    s.verdict = "No sphere count gave both angles (every pile failed to measure); see the notes in each result.json.";
    return s;
  }
  const StudyRow& r = rows[s.chosen];
  const double di = s.internal[s.chosen].mean - in.measured_internal, de = s.external[s.chosen].mean - in.measured_external;
  s.verdict = s.within_tolerance
                  ? fmt::format("Chosen: N = {}, the smallest count whose angles are both within {:g}° of the measured ones "
                                "(internal {:+.1f}°, external {:+.1f}°); its piles took {:.0f} s.",
                                r.spheres, in.tolerance, di, de, s.wall_seconds[s.chosen])
                  : fmt::format("No count reached the {:g}° tolerance. Closest: N = {} (internal {:+.1f}°, external {:+.1f}° off the "
                                "measured {:.1f}° / {:.1f}°); its piles took {:.0f} s. The contact parameters, not the sphere "
                                "count, decide the rest: calibrate friction and rolling friction.",
                                in.tolerance, r.spheres, di, de, in.measured_internal, in.measured_external, s.wall_seconds[s.chosen]);
  return s;
}

std::string study_table(const StudyInput& in, const std::vector<StudyRow>& rows, const StudySummary& s) {
  std::string t = fmt::format("| N | precision | internal ° | external ° | bulk kg/m³ | seeds | spheres | pile s |\n"
                              "|---|-----------|------------|------------|------------|-------|---------|--------|\n");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& p = rows[i].piles.front();
    t += fmt::format("| {}{} | {:.3f} | {} | {} | {:.0f} | {} | {} | {:.0f} |\n", rows[i].spheres,
                     static_cast<int>(i) == s.chosen ? " ←" : "", rows[i].doc.metrics->precision, pm(s.internal[i]),
                     pm(s.external[i]), s.bulk[i].mean, p.particles, p.spheres, s.wall_seconds[i]);
  }
  t += fmt::format("| measured | | {:.1f} | {:.1f} | | | | |\n", in.measured_internal, in.measured_external);
  return t;
}

void write_study_report(const StudyInput& in, const std::vector<StudyRow>& rows, const StudySummary& s,
                        const std::filesystem::path& dir) {
  std::vector<int> n;
  for (const auto& r : rows) n.push_back(r.spheres);
  std::vector<Spread> cost;
  for (double w : s.wall_seconds) cost.push_back({w, 0});
  write_file_atomically(dir / "angles.svg",
                        plot_svg("Angles of repose against sphere count", "degrees", n,
                                 {{"internal (drained)", s.internal}, {"external (poured)", s.external}},
                                 {{fmt::format("measured internal {:.1f}°", in.measured_internal), in.measured_internal},
                                  {fmt::format("measured external {:.1f}°", in.measured_external), in.measured_external}}));
  write_file_atomically(dir / "cost.svg", plot_svg("Cost of the piles against sphere count", "wall seconds", n, {{"piles", cost}}, {}));

  std::string csv = "spheres,precision,internal_deg,internal_sd,external_deg,external_sd,bulk_density,seeds,sphere_total,wall_seconds\n";
  nlohmann::json j{{"mesh", in.mesh},
                   {"measured", {{"internal_deg", in.measured_internal}, {"external_deg", in.measured_external}}},
                   {"tolerance_deg", in.tolerance},
                   {"scale", in.config.scale},
                   {"chosen_spheres", s.chosen >= 0 ? nlohmann::json(rows[s.chosen].spheres) : nlohmann::json()},
                   {"within_tolerance", s.within_tolerance},
                   {"verdict", s.verdict},
                   {"rows", nlohmann::json::array()}};
  const auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& p = rows[i].piles.front();
    csv += fmt::format("{},{:.4f},{:.3f},{:.3f},{:.3f},{:.3f},{:.1f},{},{},{:.1f}\n", rows[i].spheres, rows[i].doc.metrics->precision,
                       s.internal[i].mean, s.internal[i].sd, s.external[i].mean, s.external[i].sd, s.bulk[i].mean, p.particles,
                       p.spheres, s.wall_seconds[i]);
    nlohmann::json piles = nlohmann::json::array();
    for (const auto& r : rows[i].piles) piles.push_back(nlohmann::json::parse(dem::repose_json(r, in.config)));
    j["rows"].push_back({{"spheres", rows[i].spheres},
                         {"precision", rows[i].doc.metrics->precision},
                         {"internal_deg", num(s.internal[i].mean)},
                         {"internal_sd", num(s.internal[i].sd)},
                         {"external_deg", num(s.external[i].mean)},
                         {"external_sd", num(s.external[i].sd)},
                         {"bulk_density", num(s.bulk[i].mean)},
                         {"wall_seconds", s.wall_seconds[i]},
                         {"piles", piles}});
  }
  write_file_atomically(dir / "study.csv", csv);
  write_file_atomically(dir / "study.json", j.dump(2) + "\n");
  std::string md = fmt::format("# Sphere-count study: {}\n\nBox {:.0f} × {:.0f} × {:.0f} mm (scale {:g} of the paper's 200 × 200 × 34 mm), "
                               "{} pile(s) per count, tolerance {:g}°.\n\n",
                               in.mesh, in.config.L() * 1e3, in.config.H() * 1e3, in.config.W() * 1e3, in.config.scale,
                               rows.front().piles.size(), in.tolerance);
  md += study_table(in, rows, s) + "\n" + s.verdict + "\n\n![angles](angles.svg)\n\n![cost](cost.svg)\n";
  std::string notes;
  for (const auto& r : rows)
    for (std::size_t k = 0; k < r.piles.size(); ++k)
      for (const auto& note : r.piles[k].notes) notes += fmt::format("- N = {}, pile {}: {}\n", r.spheres, k + 1, note);
  if (!notes.empty()) md += "\n## Notes from the piles\n\n" + notes;
  write_file_atomically(dir / "study.md", md);
}

}  // namespace clumpkit::cli
