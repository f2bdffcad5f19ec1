// The calibration's report: calibration.md, calibration.json and calibrated.toml.
#include "clumpkit/atomic_file.hpp"
#include "calibration_plots.hpp"
#include "clumpkit/study/calibration.hpp"
#include "clumpkit/value_text.hpp"
#include "report_format.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

namespace clumpkit::study {
namespace {
using namespace report;

std::vector<std::string> factor_keys(const std::vector<Factor>& f) {
  std::vector<std::string> k;
  for (const auto& x : f) k.push_back(x.key);
  return k;
}

std::string surface_table(const CalibrationResult& r) {
  const auto names = quadratic_term_names(factor_keys(r.factors));
  std::string md = "| term (coded factors) |";
  for (const auto& resp : r.responses) md += fmt::format(" {} ({}) |", resp.name, resp.unit);
  md += "\n|---|";
  for (std::size_t i = 0; i < r.responses.size(); ++i) md += "---|";
  md += "\n";
  for (std::size_t t = 0; t < names.size(); ++t) {
    md += fmt::format("| {} |", names[t]);
    for (const auto& resp : r.responses)
      md += fmt::format(" {:.4g} ± {:.2g} |", resp.surface.coefficients[static_cast<Eigen::Index>(t)],
                        resp.surface.standard_errors[static_cast<Eigen::Index>(t)]);
    md += "\n";
  }
  const auto row = [&](const char* name, auto get) {
    md += fmt::format("| {} |", name);
    for (const auto& resp : r.responses) md += fmt::format(" {} |", get(resp.surface));
    md += "\n";
  };
  row("runs", [](const QuadraticSurface& s) { return fmt::format("{}", s.runs); });
  row("R²", [](const QuadraticSurface& s) { return fmt::format("{:.3f}", s.r2); });
  row("adjusted R²", [](const QuadraticSurface& s) { return std::isfinite(s.adjusted_r2) ? fmt::format("{:.3f}", s.adjusted_r2) : "—"; });
  row("residual sd", [](const QuadraticSurface& s) { return std::isfinite(s.residual_sd) ? fmt::format("{:.3g}", s.residual_sd) : "—"; });
  md += "| over the whole box |";
  for (const auto& resp : r.responses) md += fmt::format(" {:.4g} to {:.4g} |", resp.low, resp.high);
  md += "\n";
  row("lack of fit F (p)", [](const QuadraticSurface& s) {
    return std::isfinite(s.lack_of_fit_f) ? fmt::format("{:.2f} ({:.3f}; {} and {} dof)", s.lack_of_fit_f, s.lack_of_fit_p,
                                                        s.lack_of_fit_dof, s.pure_error_dof)
                                          : "— (no replicates or no spare points)";
  });
  return md;
}

nlohmann::json calibration_json(const CalibrationResult& r) {
  nlohmann::json j;
  j["design"] = design_name(r.design);
  for (const auto& f : r.factors) j["factors"].push_back({{"key", f.key}, {"lo", f.lo}, {"hi", f.hi}});
  for (const auto& run : r.runs)
    j["runs"].push_back({{"coded", run.coded}, {"values", run.natural}, {"internal_angle_deg", num(run.internal())},
                         {"external_angle_deg", num(run.external())}, {"bulk_density", num(run.bulk())}, {"failed", run.pile.failed},
                         {"seeds", run.pile.particles}, {"wall_seconds", run.pile.wall_seconds}});
  const auto names = quadratic_term_names(factor_keys(r.factors));
  for (const auto& resp : r.responses) {
    nlohmann::json s;
    s["name"] = resp.name;
    s["measured"] = {{"mean", num(resp.measured.mean)}, {"sd", num(resp.measured.sd)}, {"n", resp.measured.n}};
    for (std::size_t t = 0; t < names.size(); ++t)
      s["surface"]["coefficients"][names[t]] = {num(resp.surface.coefficients[static_cast<Eigen::Index>(t)]),
                                                num(resp.surface.standard_errors[static_cast<Eigen::Index>(t)])};
    s["surface"]["r2"] = num(resp.surface.r2);
    s["surface"]["adjusted_r2"] = num(resp.surface.adjusted_r2);
    s["surface"]["residual_sd"] = num(resp.surface.residual_sd);
    s["surface"]["lack_of_fit_p"] = num(resp.surface.lack_of_fit_p);
    s["predicted"] = {num(resp.predicted), num(resp.predicted_se)};
    s["over_the_box"] = {{"low", num(resp.low)}, {"high", num(resp.high)}};
    s["confirmed"] = {{"mean", num(resp.confirmed.mean)}, {"ci95", num(resp.confirmed.ci95)}, {"n", resp.confirmed.n},
                      {"p_vs_measured", num(resp.vs_measured.p)}, {"within_tolerance", resp.within_tolerance}};
    j["responses"].push_back(s);
  }
  for (std::size_t i = 0; i < r.factors.size(); ++i) j["optimum"][r.factors[i].key] = r.optimum[i];
  j["reachable"] = r.reachable;
  j["at_bounds"] = r.at_bounds;
  j["confirmed"] = r.confirmed;
  j["failed"] = r.failed;
  j["verdict"] = r.verdict;
  return j;
}

// The design's runs: each run's factor values and what its pile gave.
std::string design_table(const CalibrationResult& r) {
  std::string md = "## Design\n\n| run |";
  for (const auto& f : r.factors) md += fmt::format(" {} [{:g}, {:g}] |", f.key, f.lo, f.hi);
  md += " internal ° | external ° | bulk kg/m³ | seeds | s |\n|---|";
  for (std::size_t i = 0; i < r.factors.size() + 5; ++i) md += "---|";
  md += "\n";
  for (std::size_t k = 0; k < r.runs.size(); ++k) {
    const auto& run = r.runs[k];
    md += fmt::format("| {} |", k + 1);
    for (double v : run.natural) md += fmt::format(" {:.4g} |", v);
    if (run.pile.failed) md += " failed | | | | |\n";
    else
      md += fmt::format(" {} | {} | {} | {} | {:.0f} |\n", value_or_none(run.internal(), ""), value_or_none(run.external(), ""),
                        value_or_none(run.bulk(), "", 0), run.pile.particles, run.pile.wall_seconds);  // a side with no slope: "none"
  }
  return md;
}

// The optimum, the factors held at an end, and each response measured, predicted and confirmed.
std::string optimum_table(const CalibrationResult& r) {
  std::string md = "## Optimum\n\n";
  for (std::size_t i = 0; i < r.factors.size(); ++i) md += fmt::format("- {} = {:.4g}\n", r.factors[i].key, r.optimum[i]);
  for (const auto& f : r.at_bounds) md += fmt::format("- {}\n", f);
  md += "\n| response | measured | predicted (± se) | confirmed (95 % CI) | p | within tolerance |\n|---|---|---|---|---|---|\n";
  for (const auto& resp : r.responses)
    md += fmt::format("| {} ({}) | {:.1f} | {:.1f} ± {:.1f} | {} | {} | {} |\n", resp.name, resp.unit, resp.measured.mean, resp.predicted,
                      resp.predicted_se, ci(resp.confirmed), p_value(resp.vs_measured), resp.within_tolerance ? "yes" : "no");
  return md;
}

}  // namespace

// calibration.md (with its pictures), calibration.json and calibrated.toml.
void write_calibration_report(const CalibrationSpec& spec, const CalibrationResult& r) {
  std::string md = fmt::format("# Calibration\n\n{} over {} ({} runs, {} at the centre); each run one pile with an insertion seed "
                               "of its own; {} confirmation piles at the optimum.\n\n",
                               design_name(r.design), fmt::join(factor_keys(r.factors), ", "), r.runs.size(),
                               r.design.centre_points, spec.confirmations);
  md += design_table(r);
  md += "\n## Response surfaces\n\nQuadratic in the coded factors (−1 at the low end, +1 at the high end), least squares, ± the "
        "coefficients' standard errors; lack of fit against the centre's replicates.\n\n" +
        surface_table(r);
  std::vector<std::pair<std::string, std::string>> pictures;  // file, svg
  if (r.factors.size() >= 2)
    for (const auto& resp : r.responses) {
      std::string file = "contour_" + resp.name.substr(0, resp.name.find(' ')) + ".svg";
      pictures.emplace_back(file, contour_svg(r, resp));
    }
  pictures.emplace_back("predicted_vs_simulated.svg", predicted_vs_simulated_svg(r));
  md += "\n";
  for (const auto& [file, svg] : pictures) md += fmt::format("![{}]({})\n\n", file.substr(0, file.size() - 4), file);
  md += optimum_table(r);
  md += "\n## Verdict\n\n" + r.verdict + "\n\n`calibrated.toml` is the piling config at the optimum: `clumpkit pile CLUMP --config "
        "calibrated.toml` and `clumpkit study ... --config calibrated.toml` take it as it is.\n";
  if (!r.failed.empty()) {
    md += "\n## Failed piles\n\n";
    for (const auto& f : r.failed) md += "- " + f + "\n";
  }
  for (const auto& [file, svg] : pictures) write_file_atomically(spec.dir / file, svg);
  write_file_atomically(spec.dir / "calibration.json", calibration_json(r).dump(2) + "\n");
  write_file_atomically(spec.dir / "calibrated.toml",
                        "# The piling config at the calibration's optimum (calibration.md): every key.\n" +
                            dem::piling_config_toml(r.calibrated));
  write_file_atomically(spec.dir / "calibration.md", md);
}

}  // namespace clumpkit::study
