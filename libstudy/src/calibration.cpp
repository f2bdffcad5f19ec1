#include "clumpkit/study/calibration.hpp"

#include "clumpkit/error.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>

namespace clumpkit::study {
namespace {

double parse_number(const std::string& s, const std::string& what) {
  const auto x = finite_number(s);
  if (!x) throw Error(fmt::format("{}: '{}' is not a finite number", what, s));
  return *x;
}

// A factor's range, and both its ends as the config reader checks its key.
void check_factor(const Factor& f, const dem::PilingConfig& base) {
  if (!(f.lo < f.hi)) throw Error(fmt::format("factor {}: the low end must be below the high end", f.key));
  dem::with_piling_value(base, f.key, f.lo, "factor");
  dem::with_piling_value(base, f.key, f.hi, "factor");
}

dem::PilingConfig with_factors(const dem::PilingConfig& base, const std::vector<Factor>& factors, const std::vector<double>& natural) {
  dem::PilingConfig c = base;
  for (std::size_t i = 0; i < factors.size(); ++i) c = dem::with_piling_value(c, factors[i].key, natural[i], "factor");
  return c;
}

std::string factor_values(const std::vector<Factor>& factors, const std::vector<double>& natural) {
  std::string s;
  for (std::size_t i = 0; i < factors.size(); ++i) s += fmt::format("{}{} {:.4g}", i ? ", " : "", factors[i].key, natural[i]);
  return s;
}

// sum_r (w_r (y_r(u) - m_r))^2 and its gradient.
struct Objective {
  const std::vector<Response>* responses;
  double operator()(const std::vector<double>& u, std::vector<double>* grad) const {
    double f = 0;
    if (grad) grad->assign(u.size(), 0.0);
    for (const Response& r : *responses) {
      const double d = r.weight * (r.surface.predict(u) - r.measured.mean);
      f += d * d;
      if (grad) {
        const auto g = r.surface.gradient(u);
        for (std::size_t i = 0; i < u.size(); ++i) (*grad)[i] += 2 * d * r.weight * g[i];
      }
    }
    return f;
  }
};

// f(u) and, when asked, its gradient.
using Function = std::function<double(const std::vector<double>&, std::vector<double>*)>;

// The minimum of f over [-1, 1]^k: NLopt L-BFGS with bounds from every distinct design point;
// the lowest kept (first found on ties).
std::vector<double> minimise(const Function& objective, const std::vector<std::vector<double>>& starts, double& best) {
  const unsigned k = static_cast<unsigned>(starts.front().size());
  best = INFINITY;
  std::vector<double> best_u;
  std::set<std::vector<double>> seen;
  for (const auto& start : starts) {
    if (!seen.insert(start).second) continue;
    std::vector<double> u = start;
    nlopt_opt opt = nlopt_create(NLOPT_LD_LBFGS, k);
    const std::vector<double> lo(k, -1.0), hi(k, 1.0);
    nlopt_set_lower_bounds(opt, lo.data());
    nlopt_set_upper_bounds(opt, hi.data());
    nlopt_set_min_objective(
        opt,
        [](unsigned n, const double* x, double* g, void* data) {
          const std::vector<double> v(x, x + n);
          std::vector<double> grad;
          const double f = (*static_cast<const Function*>(data))(v, g ? &grad : nullptr);
          if (g) std::copy(grad.begin(), grad.end(), g);
          return f;
        },
        const_cast<Function*>(&objective));
    nlopt_set_ftol_abs(opt, 1e-14);
    nlopt_set_xtol_abs1(opt, 1e-10);
    nlopt_set_maxeval(opt, 2000);
    double f = 0;
    const nlopt_result status = nlopt_optimize(opt, u.data(), &f);
    nlopt_destroy(opt);
    if (status < 0 && status != NLOPT_ROUNDOFF_LIMITED) continue;
    f = objective(u, nullptr);
    if (f < best) best = f, best_u = u;
  }
  if (best_u.empty()) throw Error("the optimiser found no minimum of the fitted surfaces (NLopt failed from every start)");
  return best_u;
}

// The least and the greatest a response's surface predicts anywhere in the box, and where.
void find_reach(Response& r, const std::vector<std::vector<double>>& starts) {
  const auto signed_surface = [&r](double sign) {
    return [&r, sign](const std::vector<double>& u, std::vector<double>* grad) {
      if (grad) {
        *grad = r.surface.gradient(u);
        for (double& g : *grad) g *= sign;
      }
      return sign * r.surface.predict(u);
    };
  };
  double f = 0;
  r.low_at = minimise(signed_surface(1), starts, f);
  r.low = f;
  r.high_at = minimise(signed_surface(-1), starts, f);
  r.high = -f;
}

// Whether a coded factor value at an end of the box is held there by its range: +1 at the high
// end when `helpful` (the slope of the way things get better) is positive, -1 at the low end when
// it is negative, 0 otherwise.
int held_at_end(double u, double helpful) {
  if (u >= 1 - 1e-6 && helpful > 0) return 1;
  if (u <= -1 + 1e-6 && helpful < 0) return -1;
  return 0;
}

// What one response's reach over the box says when the measured value lies beyond it by more
// than the tolerance; empty when the box reaches it.
std::string beyond_reach(const Response& r, const std::vector<Factor>& factors) {
  const double m = r.measured.mean, tol = 1 / r.weight;
  if (m >= r.low - tol && m <= r.high + tol) return {};
  const bool above = m > r.high;
  const auto& at = above ? r.high_at : r.low_at;
  const double edge = above ? r.high : r.low;
  std::string s = fmt::format("The {} surface spans {:.1f}-{:.1f} {} over the whole box: its {} ({:.1f} ± {:.1f} {} at {}) is "
                              "{:.1f} {} {} the measured {:.1f}, so no point of the box reaches it",
                              r.name, r.low, r.high, r.unit, above ? "highest" : "lowest", edge, r.surface.prediction_se(at), r.unit,
                              factor_values(factors, natural_values(factors, at)),
                              std::abs(m - edge), r.unit, above ? "below" : "above", m);
  // The factors whose range holds the surface's extreme back: "KEY above HI" / "KEY below LO".
  std::vector<std::string> out;
  const auto g = r.surface.gradient(at);
  for (std::size_t i = 0; i < factors.size(); ++i) {
    const int end = held_at_end(at[i], above ? g[i] : -g[i]);
    if (end) out.push_back(fmt::format("{} {} {:g}", factors[i].key, end > 0 ? "above" : "below", end > 0 ? factors[i].hi : factors[i].lo));
  }
  if (out.empty())
    s += "; no factor's range holds it there, so these factors cannot bring it: another factor (or model) must. ";
  else
    s += fmt::format("; the surface would go on {} with {} (outside the range given, where the surface is an extrapolation). ",
                     above ? "rising" : "falling", fmt::join(out, " and "));
  return s;
}

}  // namespace

std::vector<Factor> default_calibration_factors() {
  return {{"seed_seed.friction", 0.34, 0.67}, {"seed_seed.rolling_friction", 0.01, 0.09}};
}

Factor parse_factor(const std::string& text, const dem::PilingConfig& base) {
  const std::size_t eq = text.find('='), colon = text.find(':', eq == std::string::npos ? 0 : eq);
  if (eq == std::string::npos || colon == std::string::npos)
    throw Error(fmt::format("factor '{}': write KEY=LO:HI, a piling-config key and its range (seed_seed.friction=0.34:0.67)", text));
  Factor f;
  f.key = text.substr(0, eq);
  f.lo = parse_number(text.substr(eq + 1, colon - eq - 1), "factor " + f.key + " low end");
  f.hi = parse_number(text.substr(colon + 1), "factor " + f.key + " high end");
  check_factor(f, base);
  return f;
}

namespace {

// The spec's settings, refused before any pile: factors given twice or out of their keys'
// ranges, angles outside [0, 90], a bulk density not positive, fewer than 2 confirmations.
void check_calibration_spec(const CalibrationSpec& spec, const std::vector<Factor>& factors) {
  std::set<std::string> keys;
  for (const Factor& f : factors) {
    if (!keys.insert(f.key).second) throw Error(fmt::format("factor {} is given twice", f.key));
    check_factor(f, spec.config);
  }
  for (const auto& [m, what] : {std::pair{spec.internal, "the measured internal angle"}, std::pair{spec.external, "the measured external angle"}})
    if (!(m.mean >= 0 && m.mean <= 90)) throw Error(fmt::format("{} must be an angle in [0, 90] degrees", what));
  if (std::isfinite(spec.bulk.mean) && !(spec.bulk.mean > 0)) throw Error("the measured bulk density must be positive, in kg/m^3");
  if (spec.confirmations < 2) throw Error("use at least 2 confirmation piles (a CI needs two)");
  if (!(spec.tolerance > 0)) throw Error("the tolerance must be positive");
}

// The design: one pile per run, each with an insertion seed of its own (the centre's
// replicates are real repeats, not one pile three times).
std::vector<PileJob> design_jobs(const CalibrationSpec& spec, const dem::PilingConfig& base, const shape::Clump& clump,
                                 const std::vector<std::vector<double>>& coded, CalibrationResult& out) {
  std::vector<PileJob> jobs;
  for (std::size_t r = 0; r < coded.size(); ++r) {
    CalibrationRun run;
    run.coded = coded[r];
    run.natural = natural_values(out.factors, coded[r]);
    PileJob job;
    job.config = with_factors(base, out.factors, run.natural);
    job.config.seed = base.seed + r;
    job.clump = &clump;
    job.dir = spec.dir / "design" / fmt::format("run{:02d}", r + 1);
    job.label = fmt::format("design run {}/{} ({})", r + 1, coded.size(), factor_values(out.factors, run.natural));
    jobs.push_back(std::move(job));
    out.runs.push_back(std::move(run));
  }
  return jobs;
}

// The design's piles into its runs, the failed ones listed.
void keep_design_piles(std::vector<dem::ReposeResult>& piles, CalibrationResult& out) {
  for (std::size_t r = 0; r < piles.size(); ++r) {
    out.runs[r].pile = std::move(piles[r]);
    if (out.runs[r].pile.failed)
      out.failed.push_back(fmt::format("design run {} ({}): {}", r + 1, factor_values(out.factors, out.runs[r].natural),
                                       out.runs[r].pile.notes.empty() ? "failed" : out.runs[r].pile.notes.back()));
  }
}

// The quadratic surface of each response over the coded design.
void fit_surfaces(const CalibrationSpec& spec, const std::vector<std::vector<double>>& coded, CalibrationResult& out) {
  const auto column = [&](double (CalibrationRun::*get)() const) {
    std::vector<double> v;
    for (const auto& r : out.runs) v.push_back((r.*get)());
    return v;
  };
  const auto add = [&](const char* name, const char* unit, const Measured& m, double weight, double (CalibrationRun::*get)() const,
                       const char* what) {
    Response resp;
    resp.name = name, resp.unit = unit, resp.measured = m, resp.weight = weight;
    resp.simulated = column(get);
    resp.surface = fit_quadratic(coded, resp.simulated, what);
    out.responses.push_back(std::move(resp));
  };
  add("internal angle", "°", spec.internal, 1 / spec.tolerance, &CalibrationRun::internal, "internal-angle");
  add("external angle", "°", spec.external, 1 / spec.tolerance, &CalibrationRun::external, "external-angle");
  if (std::isfinite(spec.bulk.mean))
    add("bulk density", "kg/m³", spec.bulk, 1 / (spec.bulk_tolerance * spec.bulk.mean), &CalibrationRun::bulk, "bulk-density");
}

// The optimum inside the box, each response's reach over it, and the factors held at an end.
void find_optimum(const CalibrationSpec& spec, const std::vector<std::vector<double>>& coded, CalibrationResult& out) {
  const Objective objective{&out.responses};
  out.optimum_coded = minimise(objective, coded, out.objective);
  for (Response& r : out.responses) find_reach(r, coded);
  out.optimum = natural_values(out.factors, out.optimum_coded);
  out.reachable = true;
  for (Response& r : out.responses) {
    r.predicted = r.surface.predict(out.optimum_coded);
    r.predicted_se = r.surface.prediction_se(out.optimum_coded);
    out.reachable = out.reachable && std::abs(r.predicted - r.measured.mean) * r.weight <= 1;
  }
  std::vector<double> g;
  objective(out.optimum_coded, &g);
  for (std::size_t i = 0; i < out.factors.size(); ++i) {
    const int end = held_at_end(out.optimum_coded[i], -g[i]);  // the objective falls along -g
    if (end)
      out.at_bounds.push_back(fmt::format("{} at its {} end {:g}: a {} value would bring the responses nearer", out.factors[i].key,
                                          end > 0 ? "high" : "low", end > 0 ? out.factors[i].hi : out.factors[i].lo,
                                          end > 0 ? "higher" : "lower"));
  }
  out.calibrated = with_factors(spec.config, out.factors, out.optimum);
}

std::string predicted_at_optimum(const CalibrationResult& out) {
  std::string s;
  for (const Response& r : out.responses) s += fmt::format("{}{} {:.4g} {}", s.empty() ? "" : ", ", r.name, r.predicted, r.unit);
  return s;
}

// Confirmation piles at the optimum, with insertion seeds the design did not use.
std::vector<PileJob> confirmation_jobs(const CalibrationSpec& spec, const dem::PilingConfig& base, const shape::Clump& clump,
                                       std::size_t design_runs, const CalibrationResult& out) {
  std::vector<PileJob> confirm;
  for (int c = 0; c < spec.confirmations; ++c) {
    PileJob job;
    job.config = with_factors(base, out.factors, out.optimum);
    job.config.seed = base.seed + design_runs + static_cast<std::uint64_t>(c);
    job.clump = &clump;
    job.dir = spec.dir / "confirm" / fmt::format("pile{}", c + 1);
    job.label = fmt::format("confirmation pile {}/{}", c + 1, spec.confirmations);
    confirm.push_back(std::move(job));
  }
  return confirm;
}

// Each response's confirmed mean and CI, its test against the measured value and its tolerance.
void judge_confirmations(CalibrationResult& out) {
  std::vector<double> a, b, rho;
  for (std::size_t c = 0; c < out.confirmations.size(); ++c) {
    const auto& p = out.confirmations[c];
    if (p.failed) out.failed.push_back(fmt::format("confirmation pile {}: {}", c + 1, p.notes.empty() ? "failed" : p.notes.back()));
    a.push_back(p.failed ? NAN : p.internal.mean_deg());
    b.push_back(p.failed ? NAN : p.external.mean_deg());
    rho.push_back(p.failed ? NAN : p.bulk_density);
  }
  const std::vector<double>* samples[] = {&a, &b, &rho};
  out.confirmed = true;
  for (std::size_t i = 0; i < out.responses.size(); ++i) {
    Response& r = out.responses[i];
    r.confirmed = estimate(*samples[i]);
    r.vs_measured = welch_test(r.confirmed, r.measured);
    r.within_tolerance = std::isfinite(r.confirmed.mean) && std::abs(r.confirmed.mean - r.measured.mean) * r.weight <= 1;
    out.confirmed = out.confirmed && r.within_tolerance;
  }
}

// The verdict's first part: calibrated, out of reach, or not confirmed.
std::string outcome_text(const CalibrationSpec& spec, const CalibrationResult& out) {
  std::string v;
  if (out.confirmed) {
    v = fmt::format("Calibrated: {}. The {} confirmation piles there give", factor_values(out.factors, out.optimum), spec.confirmations);
    for (const Response& r : out.responses)
      v += fmt::format(" {} {:.1f} ± {:.1f} {} (measured {:.1f}, p = {:.2f});", r.name, r.confirmed.mean, r.confirmed.ci95, r.unit,
                       r.measured.mean, r.vs_measured.p);
    return v + " each within its tolerance of the measured value. ";
  }
  if (!out.reachable) {
    v = fmt::format("No point in the factor box reaches the measured values by the fitted surfaces: at the nearest point ({}) "
                    "they predict",
                    factor_values(out.factors, out.optimum));
    for (const Response& r : out.responses)
      v += fmt::format(" {} {:.1f} ± {:.1f} {} against {:.1f};", r.name, r.predicted, r.predicted_se, r.unit, r.measured.mean);
    if (out.at_bounds.empty())
      v += " no factor is held at the end of its range, so the factors given cannot reach them together: add another factor. ";
    else
      v += fmt::format(" {}. ", fmt::join(out.at_bounds, "; "));
    for (const Response& r : out.responses) v += beyond_reach(r, out.factors);
    return v;
  }
  v = fmt::format("The surfaces predict the measured values at {}, but the confirmation piles there do not hold them within "
                  "the tolerance:",
                  factor_values(out.factors, out.optimum));
  for (const Response& r : out.responses)
    v += fmt::format(" {} {:.1f} ± {:.1f} {} (predicted {:.1f}, measured {:.1f});", r.name, r.confirmed.mean, r.confirmed.ci95,
                     r.unit, r.predicted, r.measured.mean);
  return v + " the surfaces are not good enough there (see their R² and lack of fit): narrow the ranges around the optimum and run "
             "again, or use more piles. ";
}

// The verdict: the outcome, then what the surfaces' fit and the failed piles take from it.
std::string calibration_verdict(const CalibrationSpec& spec, const CalibrationResult& out) {
  std::string v = outcome_text(spec, out);
  // A surface that explains little of the spread cannot say where the optimum lies.
  for (const Response& r : out.responses)
    if (!(r.surface.adjusted_r2 >= 0.5))
      v += fmt::format("The {} surface explains little of the spread between piles (adjusted R² {:.2f}, residual sd {:.2g} {}): "
                       "the factors' effects over these ranges are not distinguishable from the piles' scatter, so the optimum "
                       "and the directions above rest on noise; more centre points or repeats, larger piles, or wider ranges "
                       "would tell. ",
                       r.name, r.surface.adjusted_r2, r.surface.residual_sd, r.unit);
  for (const Response& r : out.responses)
    if (std::isfinite(r.surface.lack_of_fit_p) && r.surface.lack_of_fit_p < 0.05)
      v += fmt::format("The {} surface shows significant lack of fit (p = {:.3f}): a quadratic does not describe it over these "
                       "ranges. ",
                       r.name, r.surface.lack_of_fit_p);
  if (!out.failed.empty()) v += fmt::format("Failed piles, left out of the fit: {}. ", out.failed.size());
  return v;
}

}  // namespace

// The design's piles, the surfaces fitted to them, the optimum, its confirmation piles, the verdict.
CalibrationResult run_calibration(const CalibrationSpec& spec, const shape::Clump& clump, const PileRunner& runner_in,
                                  const std::function<void(const CalibrationProgress&)>& progress) {
  const auto say = [&](const std::string& m) {
    if (progress) progress({m});
  };
  CalibrationResult out;
  out.factors = spec.factors.empty() ? default_calibration_factors() : spec.factors;
  out.design = spec.design;
  const int k = static_cast<int>(out.factors.size());
  check_calibration_spec(spec, out.factors);
  const auto coded = design_points(spec.design, k);  // throws for a design too small for the surface
  dem::PilingConfig base = spec.config;
  base.threads = threads_per_pile(base.threads, spec.piles.jobs);
  dem::plan_piling(base, clump);  // a box too small for the seeds, before any pile
  const PileRunner runner = runner_in ? runner_in : [&](const std::vector<PileJob>& jobs) {
    return run_pile_jobs(jobs, spec.piles, say);
  };
  const auto pending = [&](const std::vector<PileJob>& js, const std::vector<dem::ReposeResult>& ps) {
    out.pending = pending_decks(js, ps);
    if (!out.pending.empty())
      say(fmt::format("{} of {} piles are decks not yet run: run them (run-decks.sh), then collect again", out.pending.size(), ps.size()));
    return !out.pending.empty();
  };

  const std::vector<PileJob> jobs = design_jobs(spec, base, clump, coded, out);
  say(fmt::format("{} over {} factor{}: {} runs ({} at the centre)", design_name(spec.design), k, k > 1 ? "s" : "", coded.size(),
                  spec.design.centre_points));
  auto piles = runner(jobs);
  if (pending(jobs, piles)) return out;
  keep_design_piles(piles, out);
  fit_surfaces(spec, coded, out);
  find_optimum(spec, coded, out);
  say(fmt::format("optimum: {}; predicted {}", factor_values(out.factors, out.optimum), predicted_at_optimum(out)));
  const std::vector<PileJob> confirm = confirmation_jobs(spec, base, clump, coded.size(), out);
  out.confirmations = runner(confirm);
  if (pending(confirm, out.confirmations)) return out;
  judge_confirmations(out);
  out.verdict = calibration_verdict(spec, out);
  return out;
}

}  // namespace clumpkit::study
