// The fitter's last steps: the constraints made exact (a sphere sticking out shrinks or moves
// in, overlapping spheres shrink to touching), the maximal polish of inside fits, the precision
// on the samples, and the choice of the layout kept (never below the greedy start).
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

// Inside containment with free radii: the exact layout re-optimised with maximal spheres, kept
// when it is more precise on the samples.
void ClumpFitter::Impl::polish_maximal(FitResult& result, const LayoutBounds& b, double r_min) const {
  if (!inside() || options.radius > 0 || options.no_overlap) return;
  std::vector<double> x;
  for (const auto& s : result.spheres) x.insert(x.end(), {s.centre.x(), s.centre.y(), s.centre.z(), s.radius});
  const FitStage stage = optimise_maximal(x, b);
  result.evaluations += stage.evaluations;
  std::vector<Sphere> polished = as_spheres(x);
  FitResult scratch;
  make_exact(polished, r_min, scratch);
  if (sample_precision(polished) <= sample_precision(result.spheres)) return;
  result.spheres = std::move(polished);
  result.stages.push_back(stage);
  result.centres_moved = scratch.centres_moved;
}

// The constraints made exact. Inside: a sphere that still sticks out past the tolerance shrinks
// (one radius: its centre moves inward instead); one that would have to shrink below the minimum
// radius moves inward first. No overlap: overlapping spheres shrink until they touch (one radius:
// their centres move apart, and back inside, until no two overlap).
void ClumpFitter::Impl::make_exact(std::vector<Sphere>& spheres, double r_min, FitResult& result) const {
  const double tol = tolerance();
  const auto contain = [&] {
    if (!inside()) return;
    for (auto& s : spheres) {
      if (fit::move_inward(*oracle, candidates, r_min, tol, s.centre)) ++result.centres_moved;
      if (options.radius <= 0) s.radius = std::min(s.radius, oracle->signed_distance(s.centre) + tol);
    }
  };
  contain();
  if (!options.no_overlap) return;
  if (options.radius <= 0) {
    fit::shrink_apart(spheres);
    std::vector<double> room;
    const double bound = std::max(r_min * 1.0001, 1.05 * max_inscribed);
    for (const auto& s : spheres) room.push_back(inside() ? std::min(bound, oracle->signed_distance(s.centre) + tol) : bound);
    fit::grow_to_touch(spheres, room);
  } else {
    for (int sweep = 0; sweep < 200 && fit::largest_overlap(spheres) > 0; ++sweep) {
      for (std::size_t i = 0; i < spheres.size(); ++i)
        for (std::size_t j = i + 1; j < spheres.size(); ++j) {
          Eigen::Vector3d d = spheres[i].centre - spheres[j].centre;
          const double gap = 2 * options.radius - d.norm();
          if (gap <= 0) continue;
          d = d.norm() > 0 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitX();
          spheres[i].centre += (0.5 * gap + 1e-9 * options.radius) * d;
          spheres[j].centre -= (0.5 * gap + 1e-9 * options.radius) * d;
        }
      contain();
    }
  }
  result.largest_overlap = fit::largest_overlap(spheres);
  if (options.radius > 0 && result.largest_overlap > 0)
    throw Error(fmt::format("{} spheres of radius {:.4g} mm do not fit inside the mesh without overlapping (the "
                            "closest pair still overlaps by {:.3g} mm): use fewer spheres or a smaller --radius",
                            spheres.size(), options.radius / mm, result.largest_overlap / mm));
  result.no_overlap_shrunk = static_cast<int>(std::count_if(
      spheres.begin(), spheres.end(), [&](const Sphere& s) { return s.radius < r_min * (1 - 1e-9); }));
}

double ClumpFitter::Impl::sample_precision(const std::vector<Sphere>& spheres) const {
  long in_both = 0, in_mesh = 0, in_clump = 0;
  for (std::size_t k = 0; k < data.points.size(); ++k) {
    const Eigen::Vector3d& p = data.points[k];
    const bool c = std::any_of(spheres.begin(), spheres.end(), [&](const Sphere& s) {
      return (p - s.centre).squaredNorm() <= s.radius * s.radius;
    });
    const bool t = data.label[k] > 0;
    in_mesh += t, in_clump += c, in_both += c && t;
  }
  return 1 - static_cast<double>(in_mesh + in_clump - 2 * in_both) / static_cast<double>(in_mesh);  // 1 - |C xor T| / |T|
}

// The layout kept is the most precise on the samples among the polished fit, the polished fit
// with every radius grown to its room inside the mesh, and the greedy start as it is: a whole-set
// optimiser handed the greedy cover can then never end below it.
void ClumpFitter::Impl::keep_best_layout(const std::vector<double>& greedy_x, double r_min, FitResult& result) const {
  result.sample_precision = sample_precision(result.spheres);
  const auto consider = [&](std::vector<Sphere> spheres, int start) {
    const double p = sample_precision(spheres);
    if (p <= result.sample_precision) return;
    result.sample_precision = p;
    result.spheres = std::move(spheres);
    result.start = start;
  };
  if (inside() && options.radius <= 0 && !options.no_overlap) {
    std::vector<Sphere> grown = result.spheres;
    for (auto& s : grown) s.radius = std::max(s.radius, oracle->signed_distance(s.centre) + tolerance());
    consider(grown, result.start);
  }
  if (options.no_overlap) return;  // the packing start is not a cover; the polish is kept
  std::vector<Sphere> greedy = as_spheres(greedy_x);
  FitResult scratch;
  make_exact(greedy, r_min, scratch);
  consider(greedy, 3);
}

}  // namespace clumpkit::shape
