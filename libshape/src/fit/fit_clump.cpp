#include "clumpkit/shape/fit_clump.hpp"

#include "../mesh_oracle.hpp"
#include "../random.hpp"
#include "../surface_samples.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/mesh_health.hpp"
#include "clumpkit/shape/mesh_properties.hpp"
#include "clumpkit/shape/mesh_split.hpp"
#include "fit_constraints.hpp"
#include "fit_objective.hpp"
#include "fit_starts.hpp"
#include "fit_impl.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlopt.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <future>
#include <mutex>
#include <thread>

namespace clumpkit::shape {

using fit::as_spheres;
using fit::Clock;
using fit::edge_stages;
using fit::mm;
using fit::Refined;

namespace {

constexpr int max_spheres = 1000;

// Stratified volume samples: columns on a jittered (y, z) grid, each with jittered x cells;
// one exact line query per column labels all its samples.
void make_volume_samples(const MeshOracle& oracle, int count, Random& rng, fit::ObjectiveData& d) {
  const Bounds b = oracle.box();
  const Eigen::Vector3d size = b.size() * 1.02, lo = b.lo - 0.01 * b.size();
  const double h = std::cbrt(size.prod() / count);
  const int nx = std::max(2, static_cast<int>(std::round(size.x() / h)));
  const int ny = std::max(2, static_cast<int>(std::round(size.y() / h)));
  const int nz = std::max(2, static_cast<int>(std::round(size.z() / h)));
  const Eigen::Vector3d cell(size.x() / nx, size.y() / ny, size.z() / nz);
  d.cell_volume = cell.prod();
  for (int j = 0; j < ny; ++j)
    for (int k = 0; k < nz; ++k) {
      const double y = lo.y() + (j + rng.uniform()) * cell.y(), z = lo.z() + (k + rng.uniform()) * cell.z();
      const auto in = oracle.inside_intervals_x(y, z);
      for (int i = 0; i < nx; ++i) {
        const double x = lo.x() + (i + rng.uniform()) * cell.x();
        bool inside = false;
        for (const auto& [a, c] : in) inside = inside || (x >= a && x <= c);
        d.points.emplace_back(x, y, z);
        d.label.push_back(inside ? 1.0 : 0.0);
      }
    }
  d.target_volume = 0;
  for (double l : d.label) d.target_volume += l * d.cell_volume;
}

// Threads for the starts: options.threads (0: the hardware's), at most one per start.
std::size_t fit_threads(int requested, std::size_t starts) {
  const std::size_t hw = std::max(1u, std::thread::hardware_concurrency());
  return std::clamp<std::size_t>(requested > 0 ? static_cast<std::size_t>(requested) : hw, 1, starts);
}

}  // namespace


void ClumpFitter::Impl::check_options(double T, double r_eq) {
  radius_given = options.min_radius > 0 || options.radius > 0;
  default_min_radius = 0.25 * T;
  if (options.containment_tolerance <= 0) options.containment_tolerance = 0.01 * r_eq;
  if (options.min_radius > 0 && options.radius > 0)
    throw Error("give one sphere radius (--radius) or a minimum radius (--min-radius), not both");
  const double given = std::max(options.min_radius, options.radius);
  if (radius_given && given > 0.5 * T)
    throw Error(fmt::format("{} {:.4g} mm is more than half the mesh thickness (T = {:.4g} mm): no such sphere fits; "
                            "use a radius below {:.4g} mm",
                            options.radius > 0 ? "the sphere radius" : "minimum radius", given / mm, T / mm,
                            0.5 * T / mm));
  if (!(options.min_reach >= 0 && options.min_reach <= 1))
    throw Error(fmt::format("the minimum reach must lie in [0, 1] (got {})", options.min_reach));
  if (!(options.reach_step_gain >= 0 && options.reach_step_gain <= 1))
    throw Error(fmt::format("the reach gain per radius step must lie in [0, 1] (got {})", options.reach_step_gain));
  if (options.volume_samples < 1000 || options.surface_samples < 100)
    throw Error("use at least 1000 volume samples and 100 surface samples");
}

// Candidate balls: inside samples with their inscribed radius, thinned to about 3000, and which
// of (about 8000) inside samples each ball covers.
void ClumpFitter::Impl::make_candidates() {
  const fit::ObjectiveData& d = data;
  std::vector<std::size_t> inside;
  for (std::size_t k = 0; k < d.points.size(); ++k)
    if (d.label[k] > 0) inside.push_back(k);
  for (std::size_t k : inside) inside_points.push_back(d.points[k]);
  if (inside.empty()) throw Error("no sample fell inside the mesh: it is too thin to fit; check its units");
  const std::size_t stride = std::max<std::size_t>(1, inside.size() / 3000);
  for (std::size_t k = 0; k < inside.size(); k += stride) {
    const Eigen::Vector3d c = d.points[inside[k]];
    const double r = oracle->signed_distance(c) + options.containment_tolerance;
    max_inscribed = std::max(max_inscribed, r);
    if (r >= floor_radius) candidates.push_back({c, r});
  }
  if (candidates.empty())
    throw Error(radius_given
                    ? fmt::format("no sphere of radius {:.4g} mm fits inside the mesh (largest inscribed radius found: "
                                  "{:.4g} mm); lower {}",
                                  floor_radius / mm, max_inscribed / mm, options.radius > 0 ? "--radius" : "--min-radius")
                    : fmt::format("no sphere of radius {:.4g} mm (two volume-sample spacings) fits inside the mesh "
                                  "(largest inscribed radius found: {:.4g} mm): the mesh is thin for its samples; "
                                  "raise --volume-samples",
                                  floor_radius / mm, max_inscribed / mm));
  const std::size_t cstride = std::max<std::size_t>(1, inside.size() / 8000);
  for (std::size_t k = 0; k < inside.size(); k += cstride) coverage_points.push_back(d.points[inside[k]]);
  covers = fit::ball_covers(candidates, coverage_points, options.radius);
}

ClumpFitter::ClumpFitter(const Mesh& mesh, const FitOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.options = options;
  I.mesh = mesh;
  const MeshHealth health = mesh_health(I.mesh);
  if (!health.closed_solid()) {
    std::string list;
    for (const auto& p : health.problems()) list += "\n  - " + p;
    throw Error("the mesh to fit is not a closed solid (fix it with `clumpkit mesh repair`):" + list);
  }
  if (!options.allow_components && health.components > 1)
    if (const std::size_t solids = split_solids(I.mesh).size(); solids > 1)
      throw Error(fmt::format("the mesh is {} separate solids, and a clump is one rigid body: split it with `clumpkit "
                              "mesh split` and fit each piece, or fit them as one rigid body with --allow-components",
                              solids));
  I.props = mesh_properties(I.mesh);
  const double r_eq = I.props.equivalent_diameter / 2;
  I.check_options(I.props.dimensions.thickness, r_eq);
  I.oracle = std::make_unique<MeshOracle>(I.mesh);

  Random rng(options.seed);
  fit::ObjectiveData& d = I.data;
  make_volume_samples(*I.oracle, I.options.volume_samples, rng, d);
  d.surface = surface_samples(I.mesh, I.options.surface_samples, rng);
  d.r_eq = r_eq;
  d.ref_centre = I.props.centroid;
  d.waviness_weight = I.options.waviness_weight;
  d.inertia_weight = I.options.inertia_weight;
  Eigen::Matrix3d it = Eigen::Matrix3d::Zero();
  double vt = 0;
  for (std::size_t k = 0; k < d.points.size(); ++k) {
    if (d.label[k] == 0) continue;
    const Eigen::Vector3d r = d.points[k] - d.ref_centre;
    it += r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose();
    vt += 1;
  }
  d.target_gyration = it / vt;
  fit::build_sample_grid(d, r_eq / 3);
  I.sample_spacing = std::cbrt(d.cell_volume);
  // The smallest ball the samples resolve: two sample spacings.
  I.floor_radius = I.radius_given ? std::max(I.options.min_radius, I.options.radius)
                                  : std::min(I.default_min_radius, 2 * I.sample_spacing);
  I.make_candidates();
}

ClumpFitter::~ClumpFitter() = default;

const FitOptions& ClumpFitter::options() const { return impl_->options; }
const Mesh& ClumpFitter::mesh() const { return impl_->mesh; }

double ClumpFitter::reach(double radius) const {
  const Impl& I = *impl_;
  fit::Bitset covered(I.covers.front().size(), 0);
  for (std::size_t c = 0; c < I.candidates.size(); ++c)
    if (I.candidates[c].radius >= radius)
      for (std::size_t w = 0; w < covered.size(); ++w) covered[w] |= I.covers[c][w];
  long n = 0;
  for (auto w : covered) n += std::popcount(w);
  return static_cast<double>(n) / static_cast<double>(I.coverage_points.size());
}

double ClumpFitter::min_radius_for(int spheres) const {
  const Impl& I = *impl_;
  if (I.options.radius > 0) return I.options.radius;
  if (I.radius_given) return I.options.min_radius;
  const std::size_t n = static_cast<std::size_t>(std::max(spheres, 1));
  const double step = 0.8;
  double r = I.default_min_radius;
  // Lowered while N balls do not fit (disjoint ones with no_overlap) or the reach is short of
  // min_reach, down to the floor.
  const auto room_for_n = [&](double radius) {
    return I.options.no_overlap ? fit::disjoint_packing(I.candidates, spheres, radius, radius, radius).size() / 4 >= n
                                : I.candidates_from(radius) >= n;
  };
  while ((!room_for_n(r) || reach(r) < I.options.min_reach) && r > I.floor_radius)
    r = std::max(I.floor_radius, step * r);
  // Then the shape's own: lowered while a step reaches reach_step_gain more of the volume (each
  // step costs 20 % of the time step), not below T/8 by this rule.
  const double lowest = std::max(I.floor_radius, 0.5 * I.default_min_radius);
  for (double here = reach(r); r * step >= lowest; r *= step) {
    const double below = reach(r * step);
    if (below - here < I.options.reach_step_gain) break;
    here = below;
  }
  return r;
}

// The minimum radius for n spheres; throws when n such spheres have no room.
double ClumpFitter::Impl::checked_min_radius(const ClumpFitter& fitter, int n) const {
  if (n < 1 || n > max_spheres)
    throw Error(fmt::format("sphere count {} is out of range; use 1 to {}", n, max_spheres));
  const double r_min = fitter.min_radius_for(n);
  if (const std::size_t room = candidates_from(r_min); static_cast<std::size_t>(n) > room)
    throw Error(radius_given
                    ? fmt::format("{} spheres do not fit: only {} candidate positions inside the mesh hold a sphere of "
                                  "the {} {:.4g} mm; use fewer spheres or a smaller {}",
                                  n, room, options.radius > 0 ? "radius" : "minimum radius", r_min / mm,
                                  options.radius > 0 ? "--radius" : "minimum radius (0, the default, has it chosen for N)")
                    : fmt::format("{} spheres do not fit: only {} candidate positions inside the mesh even at the "
                                  "smallest radius the samples resolve ({:.4g} mm); use fewer spheres or more "
                                  "volume samples",
                                  n, room, r_min / mm));
  return r_min;
}

LayoutBounds ClumpFitter::Impl::bounds(int n, double r_min) const {
  const Bounds b = oracle->box();
  LayoutBounds out{std::vector<double>(4 * static_cast<std::size_t>(n)), std::vector<double>(4 * static_cast<std::size_t>(n))};
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) out.lower[4 * i + k] = b.lo[k], out.upper[4 * i + k] = b.hi[k];
    out.lower[4 * i + 3] = r_min;
    out.upper[4 * i + 3] = options.radius > 0 ? r_min : std::max(r_min * 1.0001, 1.05 * max_inscribed);
  }
  return out;
}

// The greedy start: the greedy cover, or for disjoint spheres the greedy packing.
std::vector<double> ClumpFitter::Impl::greedy_start(int n, double r_min, const LayoutBounds& b) const {
  if (!options.no_overlap) return b.clamped(fit::greedy_cover(candidates, covers, n, r_min, options.radius));
  std::vector<double> x = fit::capped_packing(candidates, n, r_min, options.radius);
  if (static_cast<int>(x.size() / 4) < n)
    throw Error(fmt::format("only {} spheres of at least {:.4g} mm fit inside the mesh without overlapping, not {}: "
                            "use fewer spheres or a smaller {}",
                            x.size() / 4, r_min / mm, n, options.radius > 0 ? "--radius" : "--min-radius"));
  return b.clamped(x);
}

// Two starts: the greedy start, and k-means centres with their inscribed radii.
std::vector<std::vector<double>> ClumpFitter::Impl::starts(int n, double r_min, const LayoutBounds& b) const {
  std::vector<std::vector<double>> out{greedy_start(n, r_min, b)};
  Random rng(options.seed + static_cast<std::uint64_t>(n));
  std::vector<double> x;
  for (const auto& c : fit::kmeans_centres(inside_points, n, rng))
    x.insert(x.end(), {c.x(), c.y(), c.z(), oracle->signed_distance(c) + tolerance()});
  out.push_back(b.clamped(x));
  return out;
}

std::string ClumpFitter::Impl::algorithm() const {
  return fmt::format(
      "two starts ({}; k-means centres with inscribed radii), each NLopt L-BFGS on 4N parameters{}{}; then up to {} "
      "relocation rounds (the N/10 spheres covering least on their own moved to the emptiest candidate ball, kept "
      "when the objective falls); objective smooth |C xor T|/|T| + {:g} mean d^2/r_eq^2 + {:g} "
      "||G_C - G_T||^2/||G_T||^2 on {} volume and {} surface samples; soft-ball edge half-width eps {:.3g} m by stage; "
      "best start kept{}; then the most precise on the samples of it, it with radii grown to their room, and the greedy "
      "cover unpolished{}",
      options.no_overlap ? "greedy packing of disjoint balls, largest first" : "greedy maximal inscribed balls by newly covered volume",
      inside() ? " with containment (no surface sample deeper than tol inside a sphere) as a growing exterior penalty "
                 "(1e2, 1e3, 1e4), then exact projection on the mesh distance"
               : "",
      options.no_overlap ? "; no overlap (sum over pairs of max(0, r_i + r_j - d_ij)^2) as a growing exterior penalty, "
                           "then overlapping pairs shrunk (one radius: pushed apart) until they touch"
                         : "",
      options.relocation_rounds, options.waviness_weight, options.inertia_weight, data.points.size(),
      data.surface.size(), fmt::join(edge_stages(sample_spacing), ", "),
      inside() && options.radius <= 0 && !options.no_overlap
          ? ", made exact, then its centres re-optimised with every sphere as large as it can be there (r = sd(c) + tol, "
            "the exact distance) at eps h/2, kept when more precise"
          : "",
      options.radius > 0 ? fmt::format("; every radius {:.4g} m", options.radius) : "");
}

FitResult ClumpFitter::fit(int n) const {
  const Impl& I = *impl_;
  const double r_min = I.checked_min_radius(*this, n);
  const auto t0 = Clock::now();
  FitResult result;
  result.min_radius = r_min;
  result.default_min_radius = I.radius_given ? r_min : I.default_min_radius;
  result.containment_tolerance = I.tolerance();
  if (I.inside()) result.reach = reach(r_min), result.default_reach = reach(I.default_min_radius);

  const LayoutBounds bounds = I.bounds(n, r_min);
  const std::vector<std::vector<double>> starts = I.starts(n, r_min, bounds);
  // The starts are independent: each runs on a thread of its own (up to options.threads), and
  // the better is kept in start order, so the result does not depend on the thread count.
  const auto refine = [&](std::size_t s) {
    Refined r{starts[s], {}, 0};
    r.stages = I.optimise(r.x, bounds, static_cast<int>(s) + 1, 0);
    r.objective = I.final_objective(r.x);
    return r;
  };
  const std::size_t threads = fit_threads(I.options.threads, starts.size());
  std::vector<std::future<Refined>> running;
  for (std::size_t s = 1; s < threads; ++s) running.push_back(std::async(std::launch::async, refine, s));
  std::vector<Refined> refined;
  refined.push_back(refine(0));
  for (auto& r : running) refined.push_back(r.get());
  for (std::size_t s = threads; s < starts.size(); ++s) refined.push_back(refine(s));
  double best = 1e300;
  std::vector<double> best_x;
  for (std::size_t s = 0; s < refined.size(); ++s) {
    for (const auto& st : refined[s].stages) result.evaluations += st.evaluations;
    if (refined[s].objective < best) {
      best = refined[s].objective;
      best_x = refined[s].x;
      result.stages = refined[s].stages;
      result.start = static_cast<int>(s) + 1;
    }
  }
  I.relocate(best_x, best, bounds, r_min, result);
  result.objective = best;
  result.spheres = as_spheres(best_x);
  I.make_exact(result.spheres, r_min, result);
  I.polish_maximal(result, bounds, r_min);
  I.keep_best_layout(starts.front(), r_min, result);
  result.max_protrusion = std::max(0.0, max_protrusion(*I.oracle, result.spheres));
  result.smallest_radius = std::min_element(result.spheres.begin(), result.spheres.end(), [](const Sphere& a, const Sphere& b) {
                             return a.radius < b.radius;
                           })->radius;
  result.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  result.algorithm = I.algorithm();
  return result;
}

FitResult ClumpFitter::greedy(int n) const {
  const Impl& I = *impl_;
  const double r_min = I.checked_min_radius(*this, n);
  FitResult result;
  result.min_radius = r_min;
  result.default_min_radius = I.radius_given ? r_min : I.default_min_radius;
  result.containment_tolerance = I.tolerance();
  if (I.inside()) result.reach = reach(r_min);
  result.spheres = as_spheres(I.greedy_start(n, r_min, I.bounds(n, r_min)));
  I.make_exact(result.spheres, r_min, result);
  result.sample_precision = I.sample_precision(result.spheres);
  result.max_protrusion = std::max(0.0, max_protrusion(*I.oracle, result.spheres));
  result.start = 3;
  result.algorithm = "the greedy start alone, unpolished";
  return result;
}

FitResult fit_clump(const Mesh& mesh, int spheres, const FitOptions& options) {
  return ClumpFitter(mesh, options).fit(spheres);
}

}  // namespace clumpkit::shape
