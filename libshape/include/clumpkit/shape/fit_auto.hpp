#pragma once
// `-n auto`: the smallest sphere count whose clump reaches a target precision.
#include "clumpkit/shape/fit_clump.hpp"

#include <functional>
#include <string>
#include <vector>

namespace clumpkit::shape {

// The target -n auto climbs to when none is given: 0.85, where the precision of the shipped seed
// meshes flattens: sesame reaches it at 28 spheres (the paper's largest clump; 0.76 at 15), and
// above it each rung of the ladder, about 1.4 times the spheres and the cost, gains only
// 0.02-0.03 (0.89 at 38, 0.91 at 50, 0.93 at 70; docs/fitting.md).
constexpr double default_target_precision = 0.85;

struct AutoFitOptions {
  int max_spheres = 100;      // the largest count tried (the ladder's last rung at or below it)
  double min_gain_per_sphere = 0.001;  // the climb stops when a rung gains less precision than this per sphere added
  std::function<void(int spheres, double precision)> on_fit;  // after each count fitted
};

struct AutoFitStep {
  int spheres = 0;
  double precision = 0;  // 1 - |C △ T| / |T| (clump_metrics); 0 when the count did not fit
  std::string error;     // why the count did not fit, "" when it did
  FitResult fit;         // the fit, when the count fitted
};

struct AutoFit {
  double target = 0;        // the precision asked for
  int spheres = 0;          // the count chosen
  FitResult fit;            // its fit
  double precision = 0;     // its precision
  bool reached = false;     // precision >= target
  std::vector<AutoFitStep> tried;  // each count tried once, in the order tried
  std::string stopped;      // why the search ended, in words
  std::string rule;         // which rule ended it: "target", "gain per sphere", "largest count" or "no room"
  double reach_bound = 1;   // inside containment: the most precision any count can reach (the reach of its minimum radius)
  bool target_beyond_reach = false;  // the target is above reach_bound: no count can reach it
};

// Climbs the ladder 1, 2, 3, 4, 6, 8, 11, 15, 20, 28, 38, 50, 70, 100 (about 1.4x apart; on to
// 1000 with a larger max_spheres, the cap itself its last rung) until a count reaches `target`, then bisects down to the smallest count that reaches
// it. Every count is fitted once (cached). The climb stops early when a rung gains less than
// min_gain_per_sphere per sphere added over the rung below, or a count does not fit; the result is
// then the best fit found, with `reached` false and `stopped` and `rule` saying why. With inside
// containment no count can pass the reach of its smallest spheres (reach_bound): a target above
// it is said (target_beyond_reach) and the climb ends by the other rules. Throws clumpkit::Error only
// when no count fits at all, or for a target outside (0, 1).
AutoFit fit_to_precision(const ClumpFitter& fitter, double target, const AutoFitOptions& options = {});

}  // namespace clumpkit::shape
