#include "clumpkit/study/meter_campaign.hpp"

#include "clumpkit/atomic_file.hpp"
#include "clumpkit/dem/liggghts/seed_meter_liggghts.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/study/job_pool.hpp"
#include "report_format.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

namespace clumpkit::study {
namespace {

std::string values_text(const std::vector<MeterFactor>& f, const std::vector<double>& v) {
  std::string s;
  for (std::size_t i = 0; i < f.size(); ++i) s += fmt::format("{}{} {:g}{}", i ? ", " : "", f[i].name, v[i], f[i].unit == "-" ? "" : " " + f[i].unit);
  return s;
}

// The points' estimates from their runs: flow (g/min) and seeds per oscillation over the repeats.
void summarise_points(MeterCampaign& c) {
  for (auto& p : c.points) {
    std::vector<double> flow, count, cut;
    for (std::size_t i : p.runs) {
      const MeterRun& run = c.runs[i];
      if (run.failed) {
        flow.push_back(NAN), count.push_back(NAN), cut.push_back(NAN);
        continue;
      }
      const auto& r = run.result;
      flow.push_back(r.flow_g_per_min), count.push_back(r.mean);
      double cut_sum = 0;
      for (int k : r.cut_counts) cut_sum += k;
      cut.push_back(r.counts.empty() ? NAN : cut_sum / static_cast<double>(r.counts.size()));
      for (int k : r.counts) p.all_counts.push_back(k);
    }
    p.flow = estimate(flow), p.count = estimate(count), p.cut = estimate(cut);
  }
}

// The campaign's runs: every point x repeats, seeds base.seed + r, in dir/pointNN/runR.
void run_points(MeterCampaign& c, const MeterCampaignSpec& spec, const shape::Clump& clump, const std::function<void(const std::string&)>& say) {
  std::vector<MeterJob> jobs;
  for (std::size_t p = 0; p < c.points.size(); ++p)
    for (int r = 0; r < spec.repeats; ++r) {
      dem::MeterConfig cfg = spec.base;
      for (std::size_t f = 0; f < c.factors.size(); ++f) cfg = with_meter_factor(cfg, c.factors[f], c.points[p].values[f]);
      cfg.seed = spec.base.seed + static_cast<std::uint64_t>(r);
      c.points[p].runs.push_back(jobs.size());
      jobs.push_back({cfg, spec.dir / fmt::format("point{:02d}", p + 1) / fmt::format("run{}", r + 1),
                      fmt::format("{} run {}/{}", values_text(c.factors, c.points[p].values), r + 1, spec.repeats), spec.engine,
                      spec.processes});
    }
  c.runs = run_meter_jobs(jobs, clump, spec.jobs, say, spec.progress);
  summarise_points(c);
}

}  // namespace

MeterFactor meter_factor(const std::string& name) {
  if (name == "clearance") return {"clearance", "device.clearance", "mm", 1e-3};
  if (name == "angle") return {"angle", "device.oscillation_angle_deg", "°", 1};
  if (name == "opening-time" || name == "opening_time") return {"opening-time", "device.opening_time", "s", 1};
  if (const auto dot = name.find('.'); dot != std::string::npos) {  // a key of the config's own TOML
    const std::string toml = "\n" + dem::meter_config_toml(dem::MeterConfig{});
    const auto section = toml.find("\n[" + name.substr(0, dot) + "]\n");
    const auto next = section == std::string::npos ? section : toml.find("\n[", section + 1);
    const auto key = section == std::string::npos ? section : toml.find("\n" + name.substr(dot + 1) + " = ", section);
    if (key != std::string::npos && key < next) return {name, name, "-", 1};
  }
  throw Error(fmt::format("'{}' is not a meter factor; use clearance (mm), angle (degrees), opening-time (s) or a meter-config key such as "
                          "design.period", name));
}

dem::MeterConfig with_meter_factor(const dem::MeterConfig& base, const MeterFactor& f, double value) {
  return dem::with_meter_value(base, f.key, value * f.to_si, fmt::format("{} = {:g} {}", f.name, value, f.unit));
}

MeterSweep parse_meter_sweep(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error(fmt::format("sweep '{}': write FACTOR=FROM:TO:STEP or FACTOR=V1,V2,... (e.g. clearance=-10:30:5)", text));
  MeterSweep s;
  s.factor = meter_factor(text.substr(0, eq));
  const std::string rest = text.substr(eq + 1);
  std::vector<double> parts;
  const char sep = rest.find(':') != std::string::npos ? ':' : ',';
  std::stringstream ss(rest);
  for (std::string item; std::getline(ss, item, sep);) {
    const auto x = finite_number(item);
    if (!x) throw Error(fmt::format("sweep '{}': '{}' is not a finite number", text, item));
    parts.push_back(*x);
  }
  if (sep == ':') {
    if (parts.size() != 3 || !(parts[2] > 0) || parts[1] < parts[0])
      throw Error(fmt::format("sweep '{}': FROM:TO:STEP needs FROM <= TO and a positive STEP", text));
    const long n = std::lround(std::floor((parts[1] - parts[0]) / parts[2] + 1e-9)) + 1;
    if (n > 200) throw Error(fmt::format("sweep '{}': {} values; give at most 200", text, n));
    for (long k = 0; k < n; ++k) s.values.push_back(parts[0] + k * parts[2]);
  } else {
    s.values = parts;
  }
  if (s.values.size() < 2) throw Error(fmt::format("sweep '{}': a sweep needs at least 2 values", text));
  for (double v : s.values) with_meter_factor(dem::MeterConfig{}, s.factor, v);  // every value a device can be built with
  return s;
}

std::string meter_line(const std::string& label, const dem::MeterResult& r) {
  return fmt::format("{}: {:.2f} seeds per oscillation (variance {:.2f}), {:.2f} g/min, {:.2f} kg/ha, {} cut, {:.0f} s", label, r.mean,
                     r.variance, r.flow_g_per_min, r.seeding_kg_per_ha, r.cut, r.wall_seconds);
}

std::vector<MeterRun> run_meter_jobs(const std::vector<MeterJob>& jobs, const shape::Clump& clump, int at_once,
                                     const std::function<void(const std::string&)>& say, const MeterProgressSink& progress) {
  std::vector<MeterRun> runs(jobs.size());
  std::mutex io;
  run_job_pool(jobs.size(), at_once, [&](std::size_t j) {
    const MeterJob& job = jobs[j];
    MeterRun run;
    dem::MeterConfig cfg = job.config;
    if (cfg.threads == 0) cfg.threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / std::max(1, at_once));
    // A LIGGGHTS run is another run than a native one of the same config.
    const std::string fingerprint =
        dem::meter_fingerprint(cfg, clump) + (job.engine == dem::PilingEngine::native ? "" : std::string("-") + dem::piling_engine_name(job.engine));
    try {
      std::filesystem::create_directories(job.dir);
      if (std::filesystem::exists(job.dir / "meter.json") && read_stamp(job.dir / "fingerprint.txt") == fingerprint) {
        run.result = dem::read_meter_result(job.dir / "meter.json"), run.reused = true;
      } else {
        write_file_atomically(job.dir / "fingerprint.txt", fingerprint + "\n");
        write_file_atomically(job.dir / "config.toml", dem::meter_config_toml(cfg));
        dem::MeterControl control;
        control.dir = job.dir;
        if (progress) control.progress = [&progress, &job](const dem::MeterProgress& p) { progress(job.label, p); };
        run.result = job.engine == dem::PilingEngine::native
                         ? dem::run_meter(cfg, clump, control)
                         : dem::run_meter_liggghts(cfg, clump, {.dir = job.dir / "liggghts", .processes = job.processes}, control);
        write_file_atomically(job.dir / "counts.csv", dem::meter_counts_csv(run.result));
        write_file_atomically(job.dir / "meter.json", dem::meter_result_json(run.result, cfg));
      }
    } catch (const std::exception& e) {
      run.failed = true, run.error = e.what();
    }
    const std::lock_guard lock(io);
    if (say) say(run.failed ? fmt::format("{}: failed: {}", job.label, run.error)
                            : meter_line(job.label, run.result) + (run.reused ? " (finished before: reused)" : ""));
    runs[j] = std::move(run);
  });
  return runs;
}

MeterCampaign run_meter_sweep(const MeterCampaignSpec& spec, const MeterSweep& sweep, const shape::Clump& clump,
                              const std::function<void(const std::string&)>& say) {
  if (spec.repeats < 1 || spec.repeats > 1000) throw Error(fmt::format("repeats {}: give 1 to 1000", spec.repeats));
  MeterCampaign c;
  c.factors = {sweep.factor};
  for (double v : sweep.values) {
    MeterPoint p;
    p.values = {v};
    c.points.push_back(p);
  }
  run_points(c, spec, clump, say);
  if (spec.repeats < 2) c.notes.push_back("one run per value: the flow rates have no confidence intervals (3 repeats give them)");
  return c;
}

std::vector<std::pair<MeterFactor, std::pair<double, double>>> paper_meter_factors() {
  return {{meter_factor("angle"), {18, 22}}, {meter_factor("opening-time"), {0.020, 0.030}}, {meter_factor("clearance"), {3, 13}}};
}

MeterCampaign run_meter_design(const MeterCampaignSpec& spec, const std::vector<std::pair<MeterFactor, std::pair<double, double>>>& factors,
                               const DesignSpec& design, double target, const shape::Clump& clump,
                               const std::function<void(const std::string&)>& say) {
  if (!(target > 0)) throw Error(fmt::format("target flow {:g}: give a flow rate in g/min above 0", target));
  MeterCampaign c;
  c.design = design;
  c.target = target;
  std::vector<Factor> coded_factors;
  for (const auto& [f, range] : factors) {
    c.factors.push_back(f);
    c.ranges.push_back(range);
    coded_factors.push_back({f.key, range.first, range.second});
  }
  const auto coded = design_points(design, static_cast<int>(factors.size()));
  for (const auto& u : coded) {
    MeterPoint p;
    p.values = natural_values(coded_factors, u);
    c.points.push_back(p);
  }
  for (const auto& p : c.points)  // every corner of the design must be a device (before any run)
    for (std::size_t f = 0; f < c.factors.size(); ++f) with_meter_factor(spec.base, c.factors[f], p.values[f]);
  run_points(c, spec, clump, say);
  std::vector<std::vector<double>> u;
  std::vector<double> y;
  for (std::size_t p = 0; p < c.points.size(); ++p) {
    u.push_back(coded[p]);
    y.push_back(c.points[p].flow.mean);
  }
  c.surface = fit_quadratic(u, y, "meter flow rate");
  // The point of the coded box whose predicted flow is nearest the target, the nearer the centre
  // the better among equals: a grid of 21 levels per factor (a quadratic has no hidden minima between).
  const int k = static_cast<int>(factors.size()), levels = 21;
  double best = INFINITY;
  std::vector<double> at(k), best_u;
  long total = 1;
  for (int i = 0; i < k; ++i) total *= levels;
  for (long n = 0; n < total; ++n) {
    long m = n;
    double r2 = 0;
    for (int i = 0; i < k; ++i) at[i] = -1 + 2.0 * (m % levels) / (levels - 1), m /= levels, r2 += at[i] * at[i];
    const double miss = std::abs(c.surface.predict(at) - target) + 1e-6 * r2;
    if (miss < best) best = miss, best_u = at;
  }
  c.best = natural_values(coded_factors, best_u);
  c.best_flow = c.surface.predict(best_u);
  c.best_se = c.surface.prediction_se(best_u);
  if (std::abs(c.best_flow - target) > 0.05 * target)
    c.notes.push_back(fmt::format("no point of the box reaches {:g} g/min: the nearest predicts {:.2f} g/min", target, c.best_flow));
  if (std::isfinite(c.surface.adjusted_r2) && c.surface.adjusted_r2 < 0.5)
    c.notes.push_back(fmt::format("the flow surface explains little of the runs (adjusted R² {:.2f}): its optimum is not to be trusted; "
                                  "more repeats or more oscillations per run would steady the points",
                                  c.surface.adjusted_r2));
  return c;
}

namespace {

// flow.svg: the flow against the swept factor with 95 % CIs (and the paper's ends for the clearance).
std::string flow_svg(const MeterCampaign& c, const MeterCampaignSpec& spec) {
  const auto& f = c.factors[0];
  double lo = INFINITY, hi = -INFINITY, ylo = 0, yhi = -INFINITY;
  for (const auto& p : c.points) {
    lo = std::min(lo, p.values[0]), hi = std::max(hi, p.values[0]);
    if (std::isfinite(p.flow.mean)) yhi = std::max(yhi, p.flow.mean + (std::isfinite(p.flow.ci95) ? p.flow.ci95 : 0));
  }
  const bool paper = f.key == "device.clearance";
  if (paper) yhi = std::max(yhi, 10.0), lo = std::min(lo, -10.0), hi = std::max(hi, 30.0);
  if (!std::isfinite(yhi) || yhi <= 0) yhi = 1;
  const double ystep = report::tick_step(ylo, yhi);
  yhi = std::ceil(yhi / ystep) * ystep;
  const double W = 600, H = 380, l = 60, r = 20, t = 30, b = 50;
  const auto X = [&](double x) { return l + (x - lo) / std::max(hi - lo, 1e-12) * (W - l - r); };
  const auto Y = [&](double y) { return t + (yhi - y) / (yhi - ylo) * (H - t - b); };
  std::string s = fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" font-size=\"12\">\n"
                              "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"{}\" y=\"18\" font-size=\"14\">Flow rate against "
                              "{} (mean, 95 % CI over {} run(s) per point)</text>\n",
                              W, H, l, f.name, spec.repeats);
  s += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#333\"/><line x1=\"{0}\" y1=\"{2}\" x2=\"{3}\" y2=\"{2}\" stroke=\"#333\"/>\n",
                   l, t, H - b, W - r);
  for (double y = ylo; y <= yhi + 1e-9; y += ystep)
    s += fmt::format("<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{:g}</text>", l - 6, Y(y) + 4, y);
  const double xstep = report::tick_step(lo, hi);
  for (double x = std::ceil(lo / xstep) * xstep; x <= hi + 1e-9; x += xstep)
    s += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{:g}</text>", X(x), H - b + 16, x);
  s += fmt::format("\n<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{} ({})</text>\n", 0.5 * (l + W - r), H - 10, f.name, f.unit);
  s += fmt::format("<text x=\"14\" y=\"{0:.1f}\" transform=\"rotate(-90 14 {0:.1f})\" text-anchor=\"middle\">g/min</text>\n", 0.5 * (t + H - b));
  std::string line;
  for (const auto& p : c.points) {
    if (!std::isfinite(p.flow.mean)) continue;
    line += fmt::format("{:.1f},{:.1f} ", X(p.values[0]), Y(p.flow.mean));
    s += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3.5\" fill=\"#1060c0\"/>", X(p.values[0]), Y(p.flow.mean));
    if (std::isfinite(p.flow.ci95))
      s += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#1060c0\"/>", X(p.values[0]),
                       Y(std::max(ylo, p.flow.mean - p.flow.ci95)), Y(p.flow.mean + p.flow.ci95));
  }
  s += fmt::format("\n<polyline points=\"{}\" fill=\"none\" stroke=\"#1060c0\" stroke-width=\"2\"/>\n", line);
  if (paper)
    s += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#c02020\" stroke-dasharray=\"5,4\"/><text x=\"{:.1f}\" "
                     "y=\"{:.1f}\" fill=\"#c02020\">paper (EDEM): 2.4 g/min at -10 mm, 10 g/min at +30 mm</text>\n",
                     X(-10), Y(2.4), X(30), Y(10), X(-10) + 4, Y(10));
  s += "</svg>\n";
  return s;
}

// The points' table: one row per point, its factors' values and its estimates.
std::string points_table(const MeterCampaign& c, const MeterCampaignSpec& spec) {
  std::string md = "| ";
  for (const auto& f : c.factors) md += fmt::format("{} ({}) | ", f.name, f.unit);
  md += "flow g/min | seeds per oscillation | kg/ha | seeds cut per oscillation |\n|";
  for (std::size_t i = 0; i < c.factors.size() + 4; ++i) md += "---|";
  md += "\n";
  for (const auto& p : c.points) {
    md += "| ";
    for (double v : p.values) md += fmt::format("{:g} | ", v);
    const double ha = p.flow.mean / 60e3 / (spec.base.working_speed * spec.base.row_spacing) * 1e4;
    md += fmt::format("{} | {} | {} | {} |\n", report::ci(p.flow, 2, "one run"), report::ci(p.count, 2, "one run"),
                      std::isfinite(ha) ? fmt::format("{:.2f}", ha) : "—", report::ci(p.cut, 2, "one run"));
  }
  return md;
}

std::string points_csv(const MeterCampaign& c) {
  std::string csv;
  for (const auto& f : c.factors) csv += f.name + ",";
  csv += "flow_g_per_min,flow_ci95,seeds_per_oscillation,seeds_ci95,cut_per_oscillation,runs\n";
  for (const auto& p : c.points) {
    for (double v : p.values) csv += fmt::format("{:g},", v);
    csv += fmt::format("{},{},{},{},{},{}\n", p.flow.mean, p.flow.ci95, p.count.mean, p.count.ci95, p.cut.mean, p.flow.n);
  }
  return csv;
}

nlohmann::json points_json(const MeterCampaign& c) {
  using report::num;
  nlohmann::json j;
  for (const auto& f : c.factors) j["factors"].push_back({{"name", f.name}, {"key", f.key}, {"unit", f.unit}});
  for (const auto& p : c.points) {
    nlohmann::json pj;
    pj["values"] = p.values;
    pj["flow_g_per_min"] = {{"mean", num(p.flow.mean)}, {"ci95", num(p.flow.ci95)}, {"n", p.flow.n}};
    pj["seeds_per_oscillation"] = {{"mean", num(p.count.mean)}, {"ci95", num(p.count.ci95)}, {"n", p.count.n}};
    pj["cut_per_oscillation"] = {{"mean", num(p.cut.mean)}, {"ci95", num(p.cut.ci95)}, {"n", p.cut.n}};
    pj["counts"] = p.all_counts;
    j["points"].push_back(pj);
  }
  return j;
}

// A design's flow surface: its terms with their standard errors, R², the point nearest the target.
std::string surface_table(const MeterCampaign& c) {
  std::vector<std::string> k;
  for (const auto& f : c.factors) k.push_back(f.name);
  const std::vector<std::string> names = quadratic_term_names(k);
  std::string md = "\n## Flow-rate surface (coded factors)\n\n| term | coefficient ± se |\n|---|---|\n";
  for (std::size_t t = 0; t < names.size(); ++t)
    md += fmt::format("| {} | {:.4g} ± {:.2g} |\n", names[t], c.surface.coefficients[static_cast<Eigen::Index>(t)],
                      c.surface.standard_errors[static_cast<Eigen::Index>(t)]);
  md += fmt::format("\nR² {:.3f}, adjusted R² {:.3f}. Nearest the target {:g} g/min: {} (predicted {:.2f} ± {:.2f} g/min).\n", c.surface.r2,
                    c.surface.adjusted_r2, c.target, values_text(c.factors, c.best), c.best_flow, c.best_se);
  return md;
}

}  // namespace

// design.md or sweep.md, campaign.json and campaign.csv; flow.svg for a sweep.
void write_meter_campaign_report(const MeterCampaign& c, const MeterCampaignSpec& spec) {
  using report::num;
  const bool design = !c.ranges.empty();
  nlohmann::json j = points_json(c);
  std::string md = fmt::format("# Seed meter: {}\n\n{} run(s) per point (insertion seeds {} to {}), {} oscillations each; mean ± the half-width "
                               "of the 95 % confidence interval (Student t over the runs).\n\n",
                               design ? design_name(c.design) + " design" : "sweep of " + c.factors[0].name, spec.repeats, spec.base.seed,
                               spec.base.seed + spec.repeats - 1, spec.base.oscillations);
  md += points_table(c, spec);
  if (design) {
    md += surface_table(c);
    j["surface"] = {{"r2", num(c.surface.r2)}, {"adjusted_r2", num(c.surface.adjusted_r2)}};
    j["best"] = c.best;
    j["best_flow_g_per_min"] = {num(c.best_flow), num(c.best_se)};
    j["target_g_per_min"] = c.target;
  } else {
    write_file_atomically(spec.dir / "flow.svg", flow_svg(c, spec));
    md += "\n![flow rate](flow.svg)\n";
  }
  int failed = 0;
  for (const auto& r : c.runs) failed += r.failed;
  if (failed) md += fmt::format("\n{} run(s) failed (left out; their reasons are in the runs' lines).\n", failed);
  for (const auto& n : c.notes) md += "\n- " + n;
  md += "\n";
  j["notes"] = c.notes;
  j["repeats"] = spec.repeats;
  j["failed_runs"] = failed;
  const std::string name = design ? "design" : "sweep";
  write_file_atomically(spec.dir / (name + ".md"), md);
  write_file_atomically(spec.dir / "campaign.json", j.dump(2) + "\n");
  write_file_atomically(spec.dir / "campaign.csv", points_csv(c));
}

}  // namespace clumpkit::study
