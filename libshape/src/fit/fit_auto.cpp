#include "clumpkit/shape/fit_auto.hpp"

#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump.hpp"
#include "clumpkit/shape/clump_metrics.hpp"

#include <fmt/format.h>

#include <map>
#include <optional>

namespace clumpkit::shape {
namespace {

constexpr int ladder[] = {1, 2, 3, 4, 6, 8, 11, 15, 20, 28, 38, 50, 70, 100, 140, 200, 280, 400, 560, 800, 1000};

// The search: every count tried is a step of out.tried, each fitted once.
struct Climb {
  const ClumpFitter& fitter;
  const AutoFitOptions& options;
  double target;
  AutoFit& out;
  std::map<int, std::size_t> fitted;  // count -> its step in out.tried, for the counts that fitted

  // The fit of n, once; nothing when n does not fit.
  const AutoFitStep* fit(int n) {
    if (const auto it = fitted.find(n); it != fitted.end()) return &out.tried[it->second];
    for (const auto& t : out.tried)
      if (t.spheres == n) return nullptr;  // tried and failed
    try {
      AutoFitStep step{n, 0, "", fitter.fit(n)};
      step.precision = clump_metrics(canonical_clump(step.fit.spheres), fitter.mesh()).precision;
      out.tried.push_back(std::move(step));
      fitted.emplace(n, out.tried.size() - 1);
      if (options.on_fit) options.on_fit(n, out.tried.back().precision);
      return &out.tried.back();
    } catch (const Error& e) {
      out.tried.push_back({n, 0, e.what(), {}});
      if (options.on_fit) options.on_fit(n, 0);
      return nullptr;
    }
  }

  // The best precision fitted; the smallest count among equals.
  std::optional<int> best_fitted() const {
    std::optional<int> best;
    for (const auto& [n, k] : fitted)
      if (!best || out.tried[k].precision > out.tried[fitted.at(*best)].precision) best = n;
    return best;
  }

  // Up the ladder to the cap until a rung reaches the target (its count returned, with the last
  // that did not in `fail`), or a stop rule ends the climb (0 returned, the rule said in out).
  int climb(int& fail) {
    int previous = 0;
    double previous_precision = 0;
    std::vector<int> rungs;
    for (int n : ladder)
      if (n < options.max_spheres) rungs.push_back(n);
    rungs.push_back(options.max_spheres);  // the cap is the last rung
    for (int n : rungs) {
      const AutoFitStep* f = fit(n);
      if (!f) {
        out.rule = "no room";
        out.stopped = fmt::format("{} spheres do not fit ({})", n, out.tried.back().error);
        return 0;
      }
      if (f->precision >= target) return n;
      fail = n;
      // The gain per added sphere over the last rung: below the least worth its spheres, the climb ends.
      const double rate = previous > 0 ? (f->precision - previous_precision) / (n - previous) : 1.0;
      if (rate < options.min_gain_per_sphere) {
        out.rule = "gain per sphere";
        out.stopped = fmt::format("the precision gained per added sphere fell below {:g}: {:.4f} at N = {} to {:.4f} at "
                                  "N = {} ({:+.5f} a sphere)",
                                  options.min_gain_per_sphere, previous_precision, previous, f->precision, n, rate);
        return 0;
      }
      previous = n, previous_precision = f->precision;
      if (n == options.max_spheres) {
        out.rule = "largest count";
        out.stopped = fmt::format("the largest count allowed ({}) reaches only {:.4f}", n, f->precision);
      }
    }
    return 0;
  }

  // Bisect for the smallest count that reaches the target; a count that does not fit counts as
  // not reaching it.
  void bisect(int pass, int fail) {
    while (pass - fail > 1) {
      const int mid = (pass + fail) / 2;
      const AutoFitStep* f = fit(mid);
      (f && f->precision >= target ? pass : fail) = mid;
    }
    out.spheres = pass;
    out.reached = true;
    out.rule = "target";
    out.stopped = fail > 0 ? fmt::format("N = {} reaches {} and N = {} does not", pass, target, fail)
                           : fmt::format("N = {} reaches {}", pass, target);
  }
};

}  // namespace

AutoFit fit_to_precision(const ClumpFitter& fitter, double target, const AutoFitOptions& options) {
  if (!(target > 0 && target < 1))
    throw Error(fmt::format("the target precision must lie between 0 and 1 (got {}), e.g. 0.95", target));
  if (options.max_spheres < 1) throw Error(fmt::format("the largest sphere count must be at least 1 (got {})", options.max_spheres));
  if (!(options.min_gain_per_sphere >= 0 && options.min_gain_per_sphere < 1))
    throw Error(fmt::format("the least gain per added sphere must lie in [0, 1) (got {})", options.min_gain_per_sphere));
  AutoFit out;
  out.target = target;
  // Inside containment bounds the precision: C lies within T, so |C xor T| >= |T| - |C| and P is
  // at most the reach of the smallest spheres allowed (min_radius_for is smallest at the cap).
  if (fitter.options().containment == Containment::inside) {
    out.reach_bound = fitter.reach(fitter.min_radius_for(options.max_spheres));
    out.target_beyond_reach = target > out.reach_bound;
  }
  Climb search{fitter, options, target, out, {}};
  int fail = 0;
  if (const int pass = search.climb(fail); pass > 0) {
    search.bisect(pass, fail);
  } else {
    const auto b = search.best_fitted();
    if (!b) throw Error(fmt::format("no sphere count fits the mesh: {}", out.tried.back().error));
    out.spheres = *b;
  }
  const AutoFitStep& chosen = out.tried[search.fitted.at(out.spheres)];
  out.fit = chosen.fit;
  out.precision = chosen.precision;
  return out;
}

}  // namespace clumpkit::shape
