#include "pile_run.hpp"

#include "cli.hpp"
#include "progress_line.hpp"

#include "clumpkit/error.hpp"
#include "clumpkit/value_text.hpp"
#include "clumpkit/study/pile_jobs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>

namespace clumpkit::cli {

std::string pile_progress_text(const dem::PilingProgress& p, const std::string& label) {
  return fmt::format("{}{:5s} t {:.3f} s of about {:.2f} s  rms speed {:.2e} m/s  ETA {}", label.empty() ? "" : label + "  ", p.phase,
                     p.time, p.expected, p.rms_speed, human_duration(eta_seconds(p.time, p.expected, p.wall_seconds)));
}

std::function<void(const dem::PilingProgress&)> pile_progress(ProgressLine& line, const std::string& label) {
  return [&line, label](const dem::PilingProgress& p) { line.show(pile_progress_text(p, label)); };
}

std::function<void(const std::string&, const dem::PilingProgress&)> campaign_pile_progress(ProgressLine& line) {
  return [&line](const std::string& label, const dem::PilingProgress& p) { line.show(pile_progress_text(p, label)); };
}

std::string repose_summary(const dem::ReposeResult& r) {
  const auto side = [](const dem::SlopeFit& f) {
    return std::isfinite(f.angle_deg) ? fmt::format("{} over {} bins", plus_minus(f.angle_deg, f.angle_se_deg, ""), f.points)
                                      : std::string("none");
  };
  std::string s = fmt::format("internal angle {} (left {}; right {})\nexternal angle {} (left {}; right {})\n",
                              plus_minus(r.internal.mean_deg(), r.internal.se_deg()), side(r.internal.left), side(r.internal.right),
                              plus_minus(r.external.mean_deg(), r.external.se_deg()), side(r.external.left), side(r.external.right));
  double ilo = INFINITY, ihi = -INFINITY, elo = INFINITY, ehi = -INFINITY;
  for (const auto& v : r.sensitivity) {
    if (std::isfinite(v.internal_deg)) ilo = std::min(ilo, v.internal_deg), ihi = std::max(ihi, v.internal_deg);
    if (std::isfinite(v.external_deg)) elo = std::min(elo, v.external_deg), ehi = std::max(ehi, v.external_deg);
  }
  const auto span = [](double lo, double hi) {
    return lo <= hi ? fmt::format("{:.1f} to {:.1f}°", lo, hi) : std::string("none");
  };
  if (!r.sensitivity.empty())
    s += fmt::format("read-out sensitivity (bins 0.5-2 d_eq, bands 0.15-0.25 trimmed): internal {}, external {}\n", span(ilo, ihi),
                     span(elo, ehi));
  return s;
}

void apply_scale_option(dem::PilingConfig& c, const std::optional<double>& scale) {
  if (scale) dem::set_box_scale(c, *scale, "--scale");
}

study::Measured measured_option(const std::string& text, const std::string& option, double lo, double hi,
                                const std::string& unit) {
  const study::Measured m = study::parse_measured(text, option, lo, hi, unit);
  if (m.has_spread() && std::count(text.begin(), text.end(), ':') == 1)
    warn(fmt::format("{} gave an SD without n: 3 laboratory repeats assumed (write MEAN:SD:N)", option));
  return m;
}

PileEngineChoice pile_engine_choice(const std::string& engine, const std::string& collect, const std::string& dir) {
  PileEngineChoice c;
  c.hand_off = !collect.empty();
  if (c.hand_off && !engine.empty() && dem::parse_piling_engine(engine, "--engine") != dem::PilingEngine::liggghts)
    throw Error("--collect hands the piles to another machine as LIGGGHTS decks: leave out --engine native");
  c.engine = c.hand_off ? dem::PilingEngine::liggghts : engine.empty() ? dem::PilingEngine::native : dem::parse_piling_engine(engine, "--engine");
  c.dir = c.hand_off ? collect : dir;
  return c;
}

void print_pending_decks(const std::filesystem::path& dir, const std::vector<std::filesystem::path>& pending, int processes,
                         const std::string& stage, const std::string& command) {
  study::write_run_decks_script(dir, pending, processes);
  fmt::print("\n{} LIGGGHTS deck{} written and not yet run ({}). Run {}/run-decks.sh here, or each deck's directory as a cluster "
             "job (mpirun -np K liggghts -in in.piling -log log.liggghts), then run this {} command again to collect them.\n",
             pending.size(), pending.size() == 1 ? " is" : "s are", stage, dir.string(), command);
}

}  // namespace clumpkit::cli
