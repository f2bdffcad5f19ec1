// The fitter's whole-set optimisation: the smoothing stages of the soft-ball objective (L-BFGS,
// the edge narrowed stage by stage), relocation of spheres that cover nothing of their own, and
// the maximal stage of inside fits (every sphere as large as its centre allows).
#include "clumpkit/error.hpp"
#include "fit_constraints.hpp"
#include "fit_impl.hpp"

#include <fmt/format.h>
#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace clumpkit::shape {

using namespace fit;

// The objective at an edge of one sample spacing, with the constraints' last weights: how the starts are ranked.
double ClumpFitter::Impl::final_objective(const std::vector<double>& x) const {
  double e = fit::evaluate_objective(data, sample_spacing, x, nullptr).total();
  if (inside()) e += 1e4 * fit::containment_penalty(data.surface, tolerance(), data.r_eq, x.data(), x.size(), nullptr);
  if (options.no_overlap) e += 1e4 * fit::overlap_penalty(data.r_eq, x.data(), x.size(), nullptr);
  return e;
}

// Runs the smoothing stages from x (in place); returns the stage records.
std::vector<FitStage> ClumpFitter::Impl::optimise(std::vector<double>& x, const LayoutBounds& b, int start,
                                                  int first_stage) const {
  struct Context {
    const Impl* fitter;
    double eps = 0, penalty = 0;
    int evaluations = 0, stage = 0, stages = 0, n = 0, start = 0;
    nlopt_opt opt = nullptr;  // the stage's optimiser, for a stop
    bool stopped = false;
  };
  const std::vector<double> eps_stages = edge_stages(sample_spacing);  // half-width of the soft ball's edge
  const double penalty_stages[] = {1e2, 1e3, 1e4};  // weight of the constraints' penalties
  const int stage_count = static_cast<int>(eps_stages.size());
  Context ctx{this, 0, 0, 0, 0, stage_count, static_cast<int>(x.size() / 4), start};
  const auto objective = [](unsigned dimension, const double* xv, double* grad, void* data) -> double {
    auto* c = static_cast<Context*>(data);
    const Impl& I = *c->fitter;
    const std::vector<double> xs(xv, xv + dimension);
    const fit::ObjectiveTerms t = fit::evaluate_objective(I.data, c->eps, xs, grad);
    double total = t.total();
    std::vector<double> g(grad ? dimension : 0, 0.0);
    if (I.inside())
      total += c->penalty * fit::containment_penalty(I.data.surface, I.tolerance(), I.data.r_eq, xv, dimension,
                                                     grad ? g.data() : nullptr);
    if (I.options.no_overlap) total += c->penalty * fit::overlap_penalty(I.data.r_eq, xv, dimension, grad ? g.data() : nullptr);
    for (std::size_t j = 0; j < g.size(); ++j) grad[j] += c->penalty * g[j];
    ++c->evaluations;
    if (I.options.progress && c->evaluations % 25 == 0) {
      const std::lock_guard lock(I.progress_lock);
      I.options.progress({c->n, c->start, c->stage + 1, c->stages, c->evaluations, total, 1 - t.volume});
    }
    if (I.options.stop && c->evaluations % 25 == 0 && I.options.stop()) {
      c->stopped = true;
      nlopt_force_stop(c->opt);
    }
    return total;
  };

  std::vector<FitStage> stages;
  for (int s = first_stage; s < stage_count; ++s) {
    const auto ts = Clock::now();
    ctx.stage = s;
    ctx.eps = eps_stages[s];
    ctx.penalty = penalty_stages[std::min(s, 2)];
    const int before = ctx.evaluations;
    nlopt_opt opt = nlopt_create(NLOPT_LD_LBFGS, static_cast<unsigned>(x.size()));
    nlopt_set_lower_bounds(opt, b.lower.data());
    nlopt_set_upper_bounds(opt, b.upper.data());
    nlopt_set_min_objective(opt, objective, &ctx);
    nlopt_set_ftol_rel(opt, s + 1 < stage_count ? 1e-5 : 1e-7);
    nlopt_set_maxeval(opt, options.max_evaluations);
    ctx.opt = opt;
    double f = 0;
    const nlopt_result status = nlopt_optimize(opt, x.data(), &f);
    nlopt_destroy(opt);
    if (ctx.stopped) throw Stopped(fmt::format("the fit of {} spheres was stopped", ctx.n));
    if (status < 0 && status != NLOPT_ROUNDOFF_LIMITED)
      throw Error(fmt::format("the optimiser failed at stage {} (NLopt status {}); try another --seed", s + 1,
                              static_cast<int>(status)));
    stages.push_back({ctx.eps, ctx.evaluations - before, f, std::chrono::duration<double>(Clock::now() - ts).count()});
  }
  return stages;
}

// The last stage of an inside fit: every sphere as large as it can be at its centre, r_i =
// clamp(sd(c_i) + tol, r_min, r_max) with sd the exact signed distance, and only the centres
// optimised (dr_i/dc_i = grad sd). Inside containment P rises with every radius up to that room,
// so its optimum has maximal spheres (as the greedy cover's); the stages before see the surface
// only through samples, and their radii, cut back to the room afterwards, lost 1-4 % of the
// volume (the sesame at N = 10: 0.697 on the samples before the cut, 0.658 after).
FitStage ClumpFitter::Impl::optimise_maximal(std::vector<double>& x, const LayoutBounds& b) const {
  const auto t0 = Clock::now();
  const std::size_t n = x.size() / 4;
  struct Context {
    const Impl* fitter;
    const LayoutBounds* bounds;
    std::vector<double> full;             // the 4N layout the centres make
    std::vector<Eigen::Vector3d> normals;  // grad sd at each centre
    std::vector<char> at_room;             // the radius is the room (not clamped to a bound)
    int evaluations = 0;
    nlopt_opt opt = nullptr;
    bool stopped = false;
    void spread(const double* centres) {
      for (std::size_t i = 0; i < normals.size(); ++i) {
        const Eigen::Vector3d p(centres[3 * i], centres[3 * i + 1], centres[3 * i + 2]);
        const double room = fitter->oracle->signed_distance(p, &normals[i]) + fitter->tolerance();
        const double lo = bounds->lower[4 * i + 3], hi = bounds->upper[4 * i + 3];
        at_room[i] = room > lo && room < hi;
        for (int k = 0; k < 3; ++k) full[4 * i + k] = p[k];
        full[4 * i + 3] = std::clamp(room, lo, hi);
      }
    }
  };
  Context ctx{this, &b, x, std::vector<Eigen::Vector3d>(n), std::vector<char>(n)};
  constexpr double penalty = 1e4;  // the last stages' weight: binds only where a radius is held at r_min
  const auto objective = [](unsigned dimension, const double* xv, double* grad, void* data) -> double {
    auto* c = static_cast<Context*>(data);
    const Impl& I = *c->fitter;
    c->spread(xv);
    std::vector<double> g(grad ? c->full.size() : 0, 0.0), gp(g.size(), 0.0);
    const fit::ObjectiveTerms t = fit::evaluate_objective(I.data, I.sample_spacing / 2, c->full, grad ? g.data() : nullptr);
    const double p = fit::containment_penalty(I.data.surface, I.tolerance(), I.data.r_eq, c->full.data(), c->full.size(),
                                              grad ? gp.data() : nullptr);
    if (grad)
      for (std::size_t i = 0; i < dimension / 3; ++i) {
        const double dr = g[4 * i + 3] + penalty * gp[4 * i + 3];
        for (int k = 0; k < 3; ++k)
          grad[3 * i + k] = g[4 * i + k] + penalty * gp[4 * i + k] + (c->at_room[i] ? dr * c->normals[i][k] : 0.0);
      }
    ++c->evaluations;
    if (I.options.stop && c->evaluations % 25 == 0 && I.options.stop()) {
      c->stopped = true;
      nlopt_force_stop(c->opt);
    }
    return t.total() + penalty * p;
  };
  std::vector<double> centres, lower, upper;
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      centres.push_back(x[4 * i + k]), lower.push_back(b.lower[4 * i + k]), upper.push_back(b.upper[4 * i + k]);
  nlopt_opt opt = nlopt_create(NLOPT_LD_LBFGS, static_cast<unsigned>(centres.size()));
  nlopt_set_lower_bounds(opt, lower.data());
  nlopt_set_upper_bounds(opt, upper.data());
  nlopt_set_min_objective(opt, objective, &ctx);
  nlopt_set_ftol_rel(opt, 1e-7);
  nlopt_set_maxeval(opt, options.max_evaluations);
  ctx.opt = opt;
  double f = 0;
  const nlopt_result status = nlopt_optimize(opt, centres.data(), &f);
  nlopt_destroy(opt);
  if (ctx.stopped) throw Stopped(fmt::format("the fit of {} spheres was stopped", n));
  // A polish that fails (L-BFGS meeting the distance's kink at the medial axis) leaves x as it was.
  if (status < 0 && status != NLOPT_ROUNDOFF_LIMITED) return {sample_spacing / 2, ctx.evaluations, f, 0};
  ctx.spread(centres.data());
  x = ctx.full;
  return {sample_spacing / 2, ctx.evaluations, f, std::chrono::duration<double>(Clock::now() - t0).count()};
}

// Relocation: spheres that cover almost nothing on their own (buried in others, so without
// gradient) move to the candidate ball that covers the most of what is still empty; the move is
// kept only when the re-optimised objective is lower.
void ClumpFitter::Impl::relocate(std::vector<double>& best_x, double& best, const LayoutBounds& b, double r_min,
                                 FitResult& result) const {
  const int n = static_cast<int>(best_x.size() / 4);
  const auto holds = [&](const std::vector<double>& x, int i, const Eigen::Vector3d& p) {
    return (p - Eigen::Vector3d(x[4 * i], x[4 * i + 1], x[4 * i + 2])).squaredNorm() <= x[4 * i + 3] * x[4 * i + 3];
  };
  for (int round = 0; round < options.relocation_rounds && n > 1 && !options.no_overlap; ++round) {
    const std::size_t words = covers.front().size();
    std::vector<int> owners(coverage_points.size(), 0), sole(coverage_points.size(), -1);
    for (std::size_t k = 0; k < coverage_points.size(); ++k)
      for (int i = 0; i < n; ++i)
        if (holds(best_x, i, coverage_points[k])) ++owners[k], sole[k] = i;
    std::vector<int> unique(n, 0);
    for (std::size_t k = 0; k < owners.size(); ++k)
      if (owners[k] == 1) ++unique[sole[k]];
    const int moves = std::max(1, n / 10);
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](int a, int c) { return unique[a] < unique[c]; });
    std::vector<double> x = best_x;
    fit::Bitset covered(words, 0);
    std::vector<char> moving(n, 0);
    for (int m = 0; m < moves; ++m) moving[order[m]] = 1;
    for (std::size_t k = 0; k < owners.size(); ++k)
      for (int i = 0; i < n; ++i)
        if (!moving[i] && holds(x, i, coverage_points[k])) {
          covered[k / 64] |= std::uint64_t(1) << (k % 64);
          break;
        }
    for (int m = 0; m < moves; ++m) {
      std::size_t pick = 0;
      long gain_best = -1;
      for (std::size_t c = 0; c < candidates.size(); ++c) {
        if (candidates[c].radius < r_min) continue;
        long gain = 0;
        for (std::size_t w = 0; w < words; ++w) gain += std::popcount(covers[c][w] & ~covered[w]);
        if (gain > gain_best) gain_best = gain, pick = c;
      }
      for (std::size_t w = 0; w < words; ++w) covered[w] |= covers[pick][w];
      const Candidate& c = candidates[pick];
      const int i = order[m];
      x[4 * i] = c.centre.x(), x[4 * i + 1] = c.centre.y(), x[4 * i + 2] = c.centre.z();
      x[4 * i + 3] = std::clamp(c.radius, b.lower[4 * i + 3], b.upper[4 * i + 3]);
    }
    for (const auto& st : optimise(x, b, 3 + round, 1)) result.evaluations += st.evaluations;
    const double f = final_objective(x);
    ++result.relocation_rounds;
    if (f >= best) break;
    best = f;
    best_x = x;
    ++result.relocations_kept;
  }
}

}  // namespace clumpkit::shape
