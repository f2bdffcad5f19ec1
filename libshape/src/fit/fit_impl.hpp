#pragma once
// The fitter's state (ClumpFitter::Impl) and the helpers its stages share, private to libshape:
// fit_clump.cpp builds it (samples, candidates, bounds, starts) and runs fit(); fit_optimise.cpp
// the whole-set optimisation (the smoothing stages, relocation, the maximal stage);
// fit_polish.cpp the exact constraints, the final polish and the choice of the layout kept.
#include "../mesh_oracle.hpp"
#include "clumpkit/shape/fit_clump.hpp"
#include "clumpkit/shape/mesh_properties.hpp"
#include "fit_objective.hpp"
#include "fit_starts.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace clumpkit::shape {
namespace fit {

using Clock = std::chrono::steady_clock;
constexpr double mm = 1e-3;  // lengths in messages are in millimetres

// The soft ball's edge half-width per stage, from the sample spacing h: 4h, 2h, h, then h/2.
// The occupancy 1 - prod(1 - s_i) counts overlapping soft edges more than once, so at a finite
// eps the optimiser sees gaps between neighbouring spheres as covered; the bias grows with the
// spheres meeting at the surface (a 2 : 1.2 : 1 ellipsoid lost precision from N = 30 to 60,
// 0.976 to 0.961, with h last; with h/2 last it gains, 0.983 to 0.985: bench/RESULTS.md).
inline std::vector<double> edge_stages(double h) { return {4 * h, 2 * h, h, h / 2}; }

inline std::vector<Sphere> as_spheres(const std::vector<double>& x) {
  std::vector<Sphere> s;
  for (std::size_t i = 0; i + 3 < x.size(); i += 4) s.push_back({{x[i], x[i + 1], x[i + 2]}, x[i + 3]});
  return s;
}

// A layout's bounds: centres in the mesh box, radii from the minimum to 1.05x the largest
// inscribed (one radius: fixed).
struct LayoutBounds {
  std::vector<double> lower, upper;
  std::vector<double> clamped(std::vector<double> x) const {
    for (std::size_t k = 0; k < x.size(); ++k) x[k] = std::clamp(x[k], lower[k], upper[k]);
    return x;
  }
};

// A start after the optimiser: its layout, stage records and final objective.
struct Refined {
  std::vector<double> x;
  std::vector<FitStage> stages;
  double objective = 0;
};

}  // namespace fit

using fit::Candidate;
using fit::LayoutBounds;

struct ClumpFitter::Impl {
  FitOptions options;
  Mesh mesh;
  MeshProperties props;
  std::unique_ptr<MeshOracle> oracle;
  fit::ObjectiveData data;
  std::vector<Candidate> candidates;
  std::vector<fit::Bitset> covers;               // candidate -> its ball's coverage samples
  std::vector<Eigen::Vector3d> coverage_points;  // inside samples behind the bitsets
  std::vector<Eigen::Vector3d> inside_points;    // volume samples inside the mesh
  double sample_spacing = 0;
  double max_inscribed = 0;
  bool radius_given = false;       // options.min_radius or options.radius set by the caller
  double default_min_radius = 0;   // T/4
  double floor_radius = 0;         // no candidate ball is smaller
  mutable std::mutex progress_lock;  // the starts run on threads of their own: one report at a time

  bool inside() const { return options.containment == Containment::inside; }
  double tolerance() const { return options.containment_tolerance; }
  // Candidate balls of at least radius r.
  std::size_t candidates_from(double r) const {
    return static_cast<std::size_t>(std::count_if(candidates.begin(), candidates.end(),
                                                  [r](const Candidate& c) { return c.radius >= r; }));
  }
  void check_options(double T, double r_eq);
  void make_candidates();
  double checked_min_radius(const ClumpFitter& fitter, int n) const;
  LayoutBounds bounds(int n, double r_min) const;
  std::vector<double> greedy_start(int n, double r_min, const LayoutBounds& b) const;
  std::vector<std::vector<double>> starts(int n, double r_min, const LayoutBounds& b) const;
  double final_objective(const std::vector<double>& x) const;
  std::vector<FitStage> optimise(std::vector<double>& x, const LayoutBounds& b, int start, int first_stage) const;
  FitStage optimise_maximal(std::vector<double>& x, const LayoutBounds& b) const;
  void polish_maximal(FitResult& result, const LayoutBounds& b, double r_min) const;
  void relocate(std::vector<double>& best_x, double& best, const LayoutBounds& b, double r_min, FitResult& result) const;
  void make_exact(std::vector<Sphere>& spheres, double r_min, FitResult& result) const;
  void keep_best_layout(const std::vector<double>& greedy, double r_min, FitResult& result) const;
  double sample_precision(const std::vector<Sphere>& spheres) const;
  std::string algorithm() const;
};

}  // namespace clumpkit::shape
