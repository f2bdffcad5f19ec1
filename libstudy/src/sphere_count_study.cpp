#include "clumpkit/study/sphere_count_study.hpp"

#include "clumpkit/dem/piling/piling_readout.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump_file.hpp"
#include "clumpkit/shape/fit_clump.hpp"
#include "clumpkit/study/pile_jobs.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace clumpkit::study {

int piles_of(const StudySpec& spec, std::size_t row) {
  return spec.piles_per_count.empty() ? spec.repeats : spec.piles_per_count.at(row);
}

PileJobOptions pile_options(const StudySpec& spec) {
  return {.engine = spec.engine, .processes = spec.processes, .frames = spec.frames, .jobs = spec.jobs, .hand_off = spec.hand_off,
          .progress = spec.pile_progress};
}

shape::ClumpDocument fit_study_clump(const StudySpec& spec, const shape::Mesh& mesh, int n, double* seconds) {
  const shape::FitOptions options;
  const shape::ClumpFitter fitter(mesh, options);
  shape::MassSpec mass;
  mass.mass = spec.seed_mass;
  const shape::FitResult fit = fitter.fit(n);
  if (seconds) *seconds = fit.seconds;
  shape::ClumpDocument doc = shape::make_clump_document(
      mesh, fit.spheres, mass, shape::TimeStepMaterial{spec.config.seed_shear_modulus, spec.config.seed_poisson});
  doc.fit = shape::fit_record(fit, options);  // what `clumpkit fit -n N` records
  for (const std::string& note : shape::fit_notes(fit)) doc.notes.push_back(note);
  doc.source_mesh.properties = shape::mesh_properties(mesh);
  return doc;
}

PileJob study_pile_job(const StudySpec& spec, const StudyRow& row, int k, int of) {
  PileJob job;
  job.config = spec.config;
  job.config.threads = threads_per_pile(spec.config.threads, spec.jobs);
  job.config.seed = spec.config.seed + static_cast<std::uint64_t>(k);
  job.clump = &row.doc.clump;
  job.dir = spec.dir / fmt::format("N{:02d}", row.spheres) / fmt::format("pile{}", k + 1);
  job.label = fmt::format("N={:<3} pile {}/{}", row.spheres, k + 1, of);
  return job;
}

std::vector<StudyRow> run_study(const StudySpec& spec, const shape::Mesh& mesh,
                                const std::function<void(const StudyProgress&)>& progress,
                                std::vector<std::filesystem::path>* pending) {
  if (spec.counts.empty()) throw Error("the study needs at least one sphere count");
  if (spec.repeats < 1 || spec.jobs < 1) throw Error("the study needs at least one repeat and one job");
  if (!spec.piles_per_count.empty() && spec.piles_per_count.size() != spec.counts.size())
    throw Error("the study's piles per count need one number for each count");
  for (std::size_t r = 0; r < spec.piles_per_count.size(); ++r)
    if (spec.piles_per_count[r] < 1) throw Error("every count needs at least one pile");
  check_pile_options(pile_options(spec));  // before the fits
  const auto say = [&](const std::string& m) {
    if (progress) progress({m});
  };
  dem::PilingConfig config = spec.config;
  config.threads = threads_per_pile(config.threads, spec.jobs);  // the plan's rate below
  std::filesystem::create_directories(spec.dir);

  // Fits first (fast), so a box too small for the seeds is said before any pile runs.
  std::vector<StudyRow> rows;
  for (int n : spec.counts) {
    StudyRow row;
    row.spheres = n;
    row.doc = fit_study_clump(spec, mesh, n, &row.fit_seconds);
    const auto dir = spec.dir / fmt::format("N{:02d}", n);
    std::filesystem::create_directories(dir);
    shape::write_clump_file(dir / "clump.json", row.doc);
    const dem::PilingPlan plan = dem::plan_piling(config, row.doc.clump);
    say(fmt::format("N={:<3} precision {:.3f}, fitted in {:.1f} s; {} seeds to insert", n, row.doc.metrics->precision, row.fit_seconds,
                    plan.bodies));
    row.piles.resize(piles_of(spec, rows.size()));
    rows.push_back(std::move(row));
  }

  // Piles: R repeats per count, J at a time, each on cores/J threads; the larger counts first
  // (they take longest), so the last job to finish is a short one.
  struct Slot {
    std::size_t row;
    int repeat;
  };
  std::vector<Slot> slots;
  std::vector<PileJob> jobs;
  int most = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) most = std::max(most, piles_of(spec, r));
  for (int k = 0; k < most; ++k)
    for (std::size_t r = rows.size(); r-- > 0;) {
      if (k >= piles_of(spec, r)) continue;
      jobs.push_back(study_pile_job(spec, rows[r], k, piles_of(spec, r)));
      slots.push_back({r, k});
    }
  auto results = run_pile_jobs(jobs, pile_options(spec), say);
  if (pending) *pending = pending_decks(jobs, results);
  for (std::size_t j = 0; j < slots.size(); ++j) rows[slots[j].row].piles[slots[j].repeat] = std::move(results[j]);
  return rows;
}

namespace {

// One count's piles: both angles and the bulk density with their CIs, tested against the
// measured angles; equal and precise when both tests pass and both CIs are within tolerance.
RowSummary row_summary(const StudySpec& spec, const StudyRow& r) {
  RowSummary row;
  std::vector<double> a, b, rho;
  for (const auto& p : r.piles) {
    a.push_back(p.internal.mean_deg()), b.push_back(p.external.mean_deg()), rho.push_back(p.bulk_density);
    row.wall_seconds += p.wall_seconds;
  }
  row.internal = estimate(a), row.external = estimate(b), row.bulk = estimate(rho);
  row.vs_internal = welch_test(row.internal, spec.internal);
  row.vs_external = welch_test(row.external, spec.external);
  row.equal = std::isfinite(row.vs_internal.p) && std::isfinite(row.vs_external.p) && !row.vs_internal.significant(spec.alpha) &&
              !row.vs_external.significant(spec.alpha);
  row.precise = row.internal.ci95 <= spec.tolerance && row.external.ci95 <= spec.tolerance;
  return row;
}

// The plateau: the smallest N (not the largest) that no larger N differs from, in either angle.
int plateau_row(const StudySpec& spec, const StudySummary& s) {
  for (std::size_t i = 0; i + 1 < s.rows.size(); ++i) {
    bool same = true;
    for (std::size_t j = i + 1; j < s.rows.size() && same; ++j) {
      const TTest ti = welch_test(s.rows[i].internal, s.rows[j].internal), te = welch_test(s.rows[i].external, s.rows[j].external);
      same = std::isfinite(ti.p) && std::isfinite(te.p) && !ti.significant(spec.alpha) && !te.significant(spec.alpha);
    }
    if (same) return static_cast<int>(i);
  }
  return -1;
}

// What would decide a study no count matched: more repeats, calibration, a larger box.
std::string what_would_decide(const StudySpec& spec, const StudySummary& s) {
  const RowSummary& c = s.rows[s.closest];
  std::vector<std::string> would;
  bool wide = false;
  for (const auto& r : s.rows) wide = wide || !(r.internal.ci95 <= spec.tolerance) || !(r.external.ci95 <= spec.tolerance);
  if (wide) {
    const double sd = std::max(c.internal.sd, c.external.sd);
    const double n = std::isfinite(sd) ? std::ceil(std::pow(2.0 * sd / spec.tolerance, 2)) : NAN;  // t ~ 2: n = (2 s / tol)^2
    would.push_back(std::isfinite(n) ? fmt::format("more repeats (CIs wider than ±{:g}°: about {:.0f} piles per count for that "
                                                   "spread)", spec.tolerance, std::max(n, 3.0))
                                     : "more repeats (some counts have fewer than two piles with an angle)");
  }
  bool all_low = true, all_high = true;
  for (const auto& r : s.rows)
    for (auto [e, m] : {std::pair{r.internal, spec.internal.mean}, std::pair{r.external, spec.external.mean}}) {
      all_low = all_low && e.hi() < m;
      all_high = all_high && e.lo() > m;
    }
  if (all_low || all_high)
    would.push_back(fmt::format("calibration of the contact parameters: every count's angles lie {} the measured ones, so the "
                                "sphere count alone cannot reach them (`clumpkit calibrate`, friction and rolling friction)",
                                all_low ? "below" : "above"));
  if (spec.config.scale < 1) would.push_back(fmt::format("a larger box (scale {:g} now; the angles still move with scale, docs/piling.md)", spec.config.scale));
  std::string v = "What would decide it: ";
  for (std::size_t k = 0; k < would.size(); ++k) v += (k ? "; " : "") + would[k];
  return v + ". ";
}

// The choice: the matched count, or the closest and what would decide it.
std::string choice_text(const StudySpec& spec, const std::vector<StudyRow>& rows, const StudySummary& s) {
  if (s.matched >= 0) {
    const RowSummary& m = s.rows[s.matched];
    return fmt::format("Chosen: N = {}, the smallest count whose angles are both statistically equal to the measured ones (Welch, "
                       "alpha {:g}: internal {:.1f} ± {:.1f}° against {:.1f}°, p = {:.2f}; external {:.1f} ± {:.1f}° against {:.1f}°, "
                       "p = {:.2f}) with 95 % CIs within ±{:g}°; its {} piles took {:.0f} s. ",
                       rows[s.matched].spheres, spec.alpha, m.internal.mean, m.internal.ci95, spec.internal.mean, m.vs_internal.p,
                       m.external.mean, m.external.ci95, spec.external.mean, m.vs_external.p, spec.tolerance, m.internal.of,
                       m.wall_seconds);
  }
  if (s.closest >= 0) {
    const RowSummary& c = s.rows[s.closest];
    return fmt::format("No count is statistically equal to the measured {:.1f}° / {:.1f}° with CIs within ±{:g}°. Closest: N = {} "
                       "(internal {:.1f} ± {:.1f}°, {:+.1f}°; external {:.1f} ± {:.1f}°, {:+.1f}°; 95 % CIs over {} / {} piles). ",
                       spec.internal.mean, spec.external.mean, spec.tolerance, rows[s.closest].spheres, c.internal.mean, c.internal.ci95,
                       c.internal.mean - spec.internal.mean, c.external.mean, c.external.ci95, c.external.mean - spec.external.mean,
                       c.internal.n, c.external.n) +
           what_would_decide(spec, s);
  }
  return "No count gave both angles (every pile failed to measure); see the notes in each result.json. ";
}

// The failed piles and the plateau, after the choice.
std::string failures_and_plateau(const StudySpec& spec, const std::vector<StudyRow>& rows, const StudySummary& s) {
  std::string v, failed;
  for (const auto& r : rows)
    for (std::size_t k = 0; k < r.piles.size(); ++k)
      if (r.piles[k].failed) failed += fmt::format("{}N = {} pile {}", failed.empty() ? "" : ", ", r.spheres, k + 1);
  if (!failed.empty())
    v += fmt::format("Failed piles, counted as missing (their notes say why): {}. ", failed);
  if (s.plateau >= 0) {
    v += fmt::format("Plateau: from N = {} on, more spheres no longer change either angle significantly (Welch, alpha {:g}, "
                     "against every larger count)", rows[s.plateau].spheres, spec.alpha);
    bool wide = false;
    for (std::size_t i = s.plateau; i < s.rows.size(); ++i) wide = wide || !s.rows[i].precise;
    v += wide ? "; with CIs wider than the tolerance this is weak evidence (the tests have little power), not a plateau shown."
              : ".";
  } else if (rows.size() > 1) {
    v += "Plateau: none within these counts (a larger count still differs significantly, or too few piles to say).";
  }
  return v;
}

}  // namespace

StudySummary summarise(const StudySpec& spec, const std::vector<StudyRow>& rows) {
  StudySummary s;
  double best = INFINITY;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const RowSummary row = row_summary(spec, rows[i]);
    if (row.equal && row.precise && s.matched < 0) s.matched = static_cast<int>(i);
    const double worst = std::max(std::abs(row.internal.mean - spec.internal.mean), std::abs(row.external.mean - spec.external.mean));
    if (std::isfinite(worst) && worst < best) best = worst, s.closest = static_cast<int>(i);
    s.rows.push_back(row);
  }
  for (std::size_t i = 0; i + 1 < rows.size(); ++i) {
    s.rows[i].to_next_internal = welch_test(s.rows[i].internal, s.rows[i + 1].internal);
    s.rows[i].to_next_external = welch_test(s.rows[i].external, s.rows[i + 1].external);
  }
  s.plateau = plateau_row(spec, s);
  std::string v;
  if (spec.quick)
    v += "Quick preset: its piles are too small to decide N (each slope is a few bins, and one pile's sides differ by more "
         "than the effect of N); use the default scale for a decision. ";
  s.verdict = v + choice_text(spec, rows, s) + failures_and_plateau(spec, rows, s);
  return s;
}

}  // namespace clumpkit::study
