#pragma once
// Fitting an N-sphere clump to a closed mesh.
//
// Method: two starts (greedy maximal inscribed balls by newly covered volume; k-means centres),
// each refined by NLopt L-BFGS on all 4N parameters of a smooth objective
//   E = |C △ T|_smooth / |T| + w_wav mean(d(q)^2) / r_eq^2 + w_I ||G_C - G_T||^2 / ||G_T||^2,
// where the union's occupancy is o(p) = 1 - prod_i (1 - s((r_i - |p - c_i|)/eps)), s a quintic
// smoothstep over the ball's edge of half-width eps, on stratified samples, d(q) is the soft-min
// signed distance of the union at surface samples q, and G = I/V is the mass-normalised inertia
// tensor. eps shrinks over four stages (4h, 2h, h, h/2, h the sample spacing); inside containment
// is a growing exterior penalty, then an exact projection, then a last stage with every sphere
// maximal at its centre (r = exact distance + tol, centres optimised). The starts run in parallel
// and the better is kept; spheres that cover little on their own can then be relocated (off by
// default). The layout kept is the most precise on the samples of the polished fit, it with radii
// grown to their room, and the greedy start unpolished: never below the greedy cover. Breakable
// clumps (no_overlap) and one radius for all (radius) are options. See docs/fitting.md.
#include "clumpkit/shape/mesh.hpp"
#include "clumpkit/shape/sphere_union.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace clumpkit::shape {

enum class Containment { inside, free };

struct FitProgress {
  int spheres = 0;
  int start = 0;  // 1: greedy start, 2: k-means start
  int stage = 0, stages = 0;
  int evaluations = 0;
  double objective = 0;
  double precision_estimate = 0;  // 1 - smooth |C △ T| / |T| on the samples
};

struct FitOptions {
  double min_radius = 0;              // m; 0: chosen per N: T/4, lowered (x0.8 steps) until N candidate balls fit and they reach min_reach of the volume
  double min_reach = 0.9;             // with the default radius: the fraction of the volume balls of the minimum radius must be able to reach
  double reach_step_gain = 0.01;      // with the default radius: then lowered (x0.8, not below T/8) while a step reaches this much more of the volume
  double radius = 0;                  // m; > 0: every sphere has this radius (not with min_radius)
  bool no_overlap = false;            // spheres touch but do not overlap (a breakable clump: the union is the sum of the spheres)
  double waviness_weight = 0.2;
  double inertia_weight = 0.5;
  Containment containment = Containment::inside;
  double containment_tolerance = 0;   // m a sphere may stick out; 0: 1 % of r_eq
  std::uint64_t seed = 1;
  int volume_samples = 40000;
  int surface_samples = 3000;
  int max_evaluations = 1500;         // per stage
  int threads = 0;                    // for the starts (two): 0 uses the hardware's; the result does not depend on it
  int relocation_rounds = 0;          // restarts that move buried spheres to empty places (measured: no gain on the benchmark shapes, so off)
  bool allow_components = false;      // fit a mesh of several separate solids as one rigid body
  std::function<void(const FitProgress&)> progress;
  // Polled every 25 objective evaluations (from the thread of each start): true stops the fit,
  // which throws clumpkit::Stopped (an interactive caller's Ctrl-C). Keep answering true once it has.
  std::function<bool()> stop;
};

struct FitStage {
  double eps = 0;        // m, occupancy smoothing
  int evaluations = 0;
  double objective = 0;
  double seconds = 0;
};

struct FitResult {
  std::vector<Sphere> spheres;          // mesh frame
  std::vector<FitStage> stages;  // of the start kept
  int start = 0;                 // which layout was kept (1 greedy start polished, 2 k-means polished, 3 the greedy start unpolished)
  int evaluations = 0;           // over all starts
  int relocation_rounds = 0, relocations_kept = 0;
  double objective = 0;                 // final value of E
  double seconds = 0;
  double min_radius = 0, containment_tolerance = 0;  // as used, m
  double default_min_radius = 0;        // T/4, m: min_radius is below it when it was lowered for N
  double max_protrusion = 0;            // m, max_i (r_i - signed distance of c_i): how far a sphere sticks out
  int centres_moved = 0;                // inside: spheres whose centre moved inward so the minimum radius fits
  double reach = 1;                     // inside: the fraction of the volume balls of min_radius inside the mesh can reach
  double default_reach = 1;             // inside: the reach of balls of T/4, to say what lowering the radius bought
  double sample_precision = 0;          // 1 - |C xor T| / |T| on the fit's volume samples, of the layout kept
  double largest_overlap = 0;           // no_overlap: max over pairs of r_i + r_j - d_ij, m (<= 0)
  int no_overlap_shrunk = 0;            // no_overlap: spheres shrunk below min_radius to stop overlapping
  double smallest_radius = 0;           // m, of the spheres kept
  std::string algorithm;                // as recorded in the clump file
};

// Holds what is reused between sphere counts: the mesh's distance queries and samples.
class ClumpFitter {
public:
  // Throws clumpkit::Error when the mesh is not a closed solid, is several separate solids
  // (unless options.allow_components), or no sphere of the minimum radius fits inside it.
  ClumpFitter(const Mesh& mesh, const FitOptions& options);
  ~ClumpFitter();
  ClumpFitter(const ClumpFitter&) = delete;
  ClumpFitter& operator=(const ClumpFitter&) = delete;

  FitResult fit(int spheres) const;
  // The greedy start alone (made exact as a fit is), unpolished: the baseline a fit never ends below.
  FitResult greedy(int spheres) const;
  const FitOptions& options() const;
  // The minimum radius fit(spheres) uses: options.radius or options.min_radius when given, else
  // T/4 lowered in x0.8 steps (not below two volume-sample spacings) until `spheres` candidate
  // balls fit and balls that large can reach options.min_reach of the volume (a bone's shaft
  // thinner than T/4), then lowered further, not below T/8, while each step reaches
  // options.reach_step_gain more of the volume (a bean's thin rim).
  double min_radius_for(int spheres) const;
  // The fraction of the mesh's volume that balls of at least `radius` inside it can reach (the
  // union of every candidate ball that large, on the coverage samples).
  double reach(double radius) const;
  const Mesh& mesh() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One-off fit: ClumpFitter(mesh, options).fit(n).
FitResult fit_clump(const Mesh& mesh, int spheres, const FitOptions& options = {});

}  // namespace clumpkit::shape
