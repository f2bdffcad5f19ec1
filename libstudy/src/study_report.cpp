// The sphere-count study's report: study.md, study.json, study.csv and two plots.
#include "clumpkit/atomic_file.hpp"
#include "clumpkit/dem/piling/piling_readout.hpp"
#include "clumpkit/study/sphere_count_study.hpp"
#include "report_format.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace clumpkit::study {
namespace {
using namespace report;

// The first pile of a row that ran to the end (the charge and sphere count to show).
const dem::ReposeResult& shown_pile(const StudyRow& row) {
  for (const auto& p : row.piles)
    if (!p.failed) return p;
  return row.piles.front();
}


struct Series {
  std::string name;
  std::vector<Estimate> points;
};
struct Band {
  std::string name;
  double mean, half;  // a line when half is 0
};

// y(N) per series with 95 % CI bars, and horizontal measured lines or bands.
std::string plot_svg(const std::string& title, const std::string& ylabel, const std::vector<int>& n, const std::vector<Series>& series,
                     const std::vector<Band>& bands) {
  const char* colours[] = {"#1060c0", "#c02020", "#208040"};
  const double W = 600, H = 360, l = 60, r = 20, t = 30, b = 45;
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& s : series)
    for (const auto& e : s.points)
      if (std::isfinite(e.mean)) {
        const double h = std::isfinite(e.ci95) ? e.ci95 : 0;
        lo = std::min(lo, e.mean - h), hi = std::max(hi, e.mean + h);
      }
  for (const auto& band : bands) lo = std::min(lo, band.mean - band.half), hi = std::max(hi, band.mean + band.half);
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  const double step = tick_step(lo, hi);
  lo = std::floor(lo / step) * step, hi = std::ceil(hi / step) * step;
  if (hi <= lo) hi = lo + step;
  const double n0 = n.front() - 1, n1 = n.back() + 1;
  const auto X = [&](double x) { return l + (x - n0) / (n1 - n0) * (W - l - r); };
  const auto Y = [&](double y) { return t + (hi - y) / (hi - lo) * (H - t - b); };
  std::string s = fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" "
                              "font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
                              "<text x=\"{}\" y=\"18\" font-size=\"14\">{}</text>\n",
                              W, H, l, title);
  for (std::size_t k = 0; k < bands.size(); ++k) {
    const char* c = colours[k % 3];
    if (bands[k].half > 0)
      s += fmt::format("<rect x=\"{}\" y=\"{:.1f}\" width=\"{}\" height=\"{:.1f}\" fill=\"{}\" fill-opacity=\"0.12\"/>\n", l,
                       Y(bands[k].mean + bands[k].half), W - r - l, Y(bands[k].mean - bands[k].half) - Y(bands[k].mean + bands[k].half), c);
    s += fmt::format("<line x1=\"{}\" y1=\"{:.1f}\" x2=\"{}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-dasharray=\"5,4\"/><text x=\"{}\" "
                     "y=\"{:.1f}\" fill=\"{}\">{}</text>\n",
                     l, Y(bands[k].mean), W - r, Y(bands[k].mean), c, l + 6, Y(bands[k].mean) - 4, c, bands[k].name);
  }
  s += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#333\"/><line x1=\"{0}\" y1=\"{2}\" x2=\"{3}\" "
                   "y2=\"{2}\" stroke=\"#333\"/>\n",
                   l, t, H - b, W - r);
  for (double y = lo; y <= hi + 1e-9 * step; y += step)
    s += fmt::format("<line x1=\"{}\" y1=\"{:.1f}\" x2=\"{}\" y2=\"{:.1f}\" stroke=\"#333\"/><text x=\"{}\" y=\"{:.1f}\" "
                     "text-anchor=\"end\">{:g}</text>\n",
                     l - 4, Y(y), l, Y(y), l - 6, Y(y) + 4, std::round(y / step) * step);
  for (int x : n) s += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", X(x), H - b + 16, x);
  s += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">spheres per clump</text>\n", 0.5 * (l + W - r), H - 8);
  s += fmt::format("<text x=\"14\" y=\"{:.1f}\" transform=\"rotate(-90 14 {:.1f})\" text-anchor=\"middle\">{}</text>\n",
                   0.5 * (t + H - b), 0.5 * (t + H - b), ylabel);
  for (std::size_t k = 0; k < series.size(); ++k) {
    const char* c = colours[k % 3];
    std::string pts;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const Estimate& e = series[k].points[i];
      if (!std::isfinite(e.mean)) continue;
      const double dx = (static_cast<double>(k) - 0.5 * (series.size() - 1)) * 4;  // side by side
      pts += fmt::format("{:.1f},{:.1f} ", X(n[i]) + dx, Y(e.mean));
      s += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3.5\" fill=\"{}\"/>", X(n[i]) + dx, Y(e.mean), c);
      if (std::isfinite(e.ci95))
        s += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"{3}\"/>", X(n[i]) + dx,
                         Y(e.mean - e.ci95), Y(e.mean + e.ci95), c);
    }
    s += fmt::format("\n<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"/>\n", pts, c);
    s += fmt::format("<text x=\"{}\" y=\"{}\" fill=\"{}\">{}</text>\n", W - r - 220, H - b - 10 - 16 * (series.size() - 1 - k), c,
                     series[k].name);
  }
  return s + "</svg>\n";
}

// The measured value's band: its 95 % CI when the spread is known, else a line.
Band measured_band(const std::string& name, const Measured& m) {
  const double half = m.has_spread() ? student_t_quantile(0.975, m.n - 1) * m.sd / std::sqrt(m.n) : 0;
  return {m.has_spread() ? fmt::format("{} {:.1f} ± {:.1f}°", name, m.mean, half) : fmt::format("{} {:.1f}°", name, m.mean), m.mean, half};
}

std::string measured_text(const Measured& m) {
  return m.has_spread() ? fmt::format("{:.1f} (sd {:.1f}, n {})", m.mean, m.sd, m.n) : fmt::format("{:.1f}", m.mean);
}

}  // namespace

std::string study_table(const StudySpec& spec, const std::vector<StudyRow>& rows, const StudySummary& s) {
  std::string t = "| N | precision | internal ° (95 % CI) | p | external ° (95 % CI) | p | bulk kg/m³ (95 % CI) | seeds | spheres | "
                  "pile s |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const RowSummary& r = s.rows[i];
    const auto& p = shown_pile(rows[i]);
    std::string mark;
    if (static_cast<int>(i) == s.matched) mark += " ← chosen";
    else if (s.matched < 0 && static_cast<int>(i) == s.closest) mark += " ← closest";
    if (static_cast<int>(i) == s.plateau) mark += " (plateau)";
    t += fmt::format("| {}{} | {:.3f} | {} | {} | {} | {} | {} | {} | {} | {:.0f} |\n", rows[i].spheres, mark, rows[i].doc.metrics->precision,
                     ci(r.internal), p_value(r.vs_internal), ci(r.external), p_value(r.vs_external), ci(r.bulk, 0), p.particles,
                     p.spheres, r.wall_seconds);
  }
  t += fmt::format("| measured | | {} | | {} | | | | | |\n", measured_text(spec.internal), measured_text(spec.external));
  return t;
}

namespace {

// angles.svg (both angles with their CIs against N, the measured bands) and cost.svg.
void write_study_plots(const StudySpec& spec, const std::vector<StudyRow>& rows, const StudySummary& s) {
  std::vector<int> n;
  for (const auto& r : rows) n.push_back(r.spheres);
  std::vector<Estimate> ia, ea, cost;
  for (const auto& r : s.rows) {
    ia.push_back(r.internal), ea.push_back(r.external);
    Estimate c;
    c.mean = r.wall_seconds, c.n = c.of = 1;
    cost.push_back(c);
  }
  write_file_atomically(spec.dir / "angles.svg",
                        plot_svg("Angles of repose against sphere count (mean, 95 % CI)", "degrees", n,
                                 {{"internal (drained)", ia}, {"external (poured)", ea}},
                                 {measured_band("measured internal", spec.internal), measured_band("measured external", spec.external)}));
  write_file_atomically(spec.dir / "cost.svg", plot_svg("Cost of the piles against sphere count", "wall seconds (all piles of N)", n,
                                                        {{"piles", cost}}, {}));
}

std::string study_csv(const std::vector<StudyRow>& rows, const StudySummary& s) {
  std::string csv = "spheres,precision,internal_deg,internal_ci95,internal_n,internal_p,external_deg,external_ci95,external_n,"
                    "external_p,bulk_density,bulk_ci95,seeds,sphere_total,wall_seconds\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const RowSummary& r = s.rows[i];
    const auto& p = shown_pile(rows[i]);
    csv += fmt::format("{},{:.4f},{:.3f},{:.3f},{},{:.4f},{:.3f},{:.3f},{},{:.4f},{:.1f},{:.1f},{},{},{:.1f}\n", rows[i].spheres,
                       rows[i].doc.metrics->precision, r.internal.mean, r.internal.ci95, r.internal.n, r.vs_internal.p, r.external.mean,
                       r.external.ci95, r.external.n, r.vs_external.p, r.bulk.mean, r.bulk.ci95, p.particles, p.spheres, r.wall_seconds);
  }
  return csv;
}

nlohmann::json study_json(const StudySpec& spec, const std::vector<StudyRow>& rows, const StudySummary& s) {
  const auto measured_json = [](const Measured& m) {
    return nlohmann::json{{"mean_deg", m.mean}, {"sd_deg", num(m.sd)}, {"n", m.n}};
  };
  nlohmann::json j{{"mesh", spec.mesh_name},
                   {"measured", {{"internal", measured_json(spec.internal)}, {"external", measured_json(spec.external)}}},
                   {"tolerance_deg", spec.tolerance},
                   {"alpha", spec.alpha},
                   {"repeats", spec.repeats},
                   {"sequence", spec.sequence},
                   {"scale", spec.config.scale},
                   {"engine", dem::piling_engine_name(spec.engine)},
                   {"quick_preset", spec.quick},
                   {"chosen_spheres", s.matched >= 0 ? nlohmann::json(rows[s.matched].spheres) : nlohmann::json()},
                   {"closest_spheres", s.closest >= 0 ? nlohmann::json(rows[s.closest].spheres) : nlohmann::json()},
                   {"plateau_spheres", s.plateau >= 0 ? nlohmann::json(rows[s.plateau].spheres) : nlohmann::json()},
                   {"verdict", s.verdict},
                   {"rows", nlohmann::json::array()}};
  const auto est = [](const Estimate& e) {
    return nlohmann::json{{"mean", num(e.mean)}, {"sd", num(e.sd)}, {"ci95", num(e.ci95)}, {"n", e.n}, {"of", e.of}};
  };
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const RowSummary& r = s.rows[i];
    nlohmann::json piles = nlohmann::json::array();
    for (const auto& pile : rows[i].piles) piles.push_back(nlohmann::json::parse(dem::repose_json(pile, spec.config)));
    j["rows"].push_back({{"spheres", rows[i].spheres},
                         {"precision", rows[i].doc.metrics->precision},
                         {"internal", est(r.internal)},
                         {"external", est(r.external)},
                         {"bulk_density", est(r.bulk)},
                         {"p_internal_vs_measured", num(r.vs_internal.p)},
                         {"p_external_vs_measured", num(r.vs_external.p)},
                         {"p_internal_vs_next", num(r.to_next_internal.p)},
                         {"p_external_vs_next", num(r.to_next_external.p)},
                         {"statistically_equal", r.equal},
                         {"cis_within_tolerance", r.precise},
                         {"wall_seconds", r.wall_seconds},
                         {"piles", piles}});
  }
  if (!spec.calibration.empty()) j["calibration"] = spec.calibration;
  return j;
}

// study.md's head: the box, the piles per count and their seeds, the engine, the statistics used.
std::string study_heading(const StudySpec& spec, const std::vector<StudyRow>& rows) {
  const dem::PilingConfig& c = spec.config;
  int fewest = piles_of(spec, 0), most = fewest;
  for (std::size_t r = 1; r < rows.size(); ++r) fewest = std::min(fewest, piles_of(spec, r)), most = std::max(most, piles_of(spec, r));
  const std::string per_count = fewest == most ? std::to_string(most) : fmt::format("{}-{}", fewest, most);
  std::string md = fmt::format("# Sphere-count study: {}\n\nBox {:.0f} × {:.0f} × {:.0f} mm (scale {:g} of the paper's 200 × 200 × 34 mm), "
                               "{} pile(s) per count (insertion seeds {} to {}), engine {}; angles as mean ± the half-width of the "
                               "95 % confidence interval (Student t over the piles that gave a value); p: Welch's t-test against the "
                               "measured value (α {:g}); tolerance ±{:g}°.\n\n",
                               spec.mesh_name, c.L() * 1e3, c.H() * 1e3, c.W() * 1e3, c.scale, per_count, c.seed,
                               c.seed + most - 1, dem::piling_engine_name(spec.engine), spec.alpha, spec.tolerance);
  if (!spec.calibration.empty()) md += "Contact parameters: " + spec.calibration + "\n\n";
  return md;
}

std::string study_markdown(const StudySpec& spec, const std::vector<StudyRow>& rows, const StudySummary& s) {
  std::string md = study_heading(spec, rows) + study_table(spec, rows, s) + "\n" + s.verdict + "\n\n";
  for (std::size_t i = 0; i < s.rows.size(); ++i) {
    const RowSummary& r = s.rows[i];
    if (r.internal.ci95 > spec.tolerance || r.external.ci95 > spec.tolerance)
      md += fmt::format("- N = {}: a 95 % CI is wider than the ±{:g}° tolerance (internal ±{:.1f}°, external ±{:.1f}°).\n", rows[i].spheres,
                        spec.tolerance, r.internal.ci95, r.external.ci95);
  }
  md += "\n![angles](angles.svg)\n\n![cost](cost.svg)\n\n## One pile per count (side view through the glass, fitted bins marked)\n\n";
  for (const auto& r : rows) md += fmt::format("N = {}: ![N = {}, pile 1](N{:02d}/pile1/profile.svg)\n\n", r.spheres, r.spheres, r.spheres);
  std::string notes;
  for (const auto& r : rows)
    for (std::size_t k = 0; k < r.piles.size(); ++k)
      for (const auto& note : r.piles[k].notes) notes += fmt::format("- N = {}, pile {}: {}\n", r.spheres, k + 1, note);
  if (!notes.empty()) md += "## Notes from the piles\n\n" + notes;
  if (!spec.sequence.empty()) {
    md += "\n## The piles added until decided (one at a time, each where the decision was least settled)\n\n";
    for (const auto& line : spec.sequence) md += "- " + line + "\n";
  }
  return md;
}

}  // namespace

void write_study_report(const StudySpec& spec, const std::vector<StudyRow>& rows, const StudySummary& s) {
  write_study_plots(spec, rows, s);
  write_file_atomically(spec.dir / "study.csv", study_csv(rows, s));
  write_file_atomically(spec.dir / "study.json", study_json(spec, rows, s).dump(2) + "\n");
  write_file_atomically(spec.dir / "study.md", study_markdown(spec, rows, s));
}

}  // namespace clumpkit::study
