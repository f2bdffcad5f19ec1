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

namespace {

using Clock = std::chrono::steady_clock;
using fit::Candidate;
constexpr int max_spheres = 1000;
constexpr double mm = 1e-3;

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

// The soft ball's edge half-width per stage, from the sample spacing h: 4h, 2h, h, then h/2.
// The occupancy 1 - prod(1 - s_i) counts overlapping soft edges more than once, so at a finite
// eps the optimiser sees gaps between neighbouring spheres as covered; the bias grows with the
// spheres meeting at the surface (a 2 : 1.2 : 1 ellipsoid lost precision from N = 30 to 60,
// 0.976 to 0.961, with h last; with h/2 last it gains, 0.983 to 0.985: bench/RESULTS.md).
std::vector<double> edge_stages(double h) { return {4 * h, 2 * h, h, h / 2}; }

// Threads for the starts: options.threads (0: the hardware's), at most one per start.
std::size_t fit_threads(int requested, std::size_t starts) {
  const std::size_t hw = std::max(1u, std::thread::hardware_concurrency());
  return std::clamp<std::size_t>(requested > 0 ? static_cast<std::size_t>(requested) : hw, 1, starts);
}

std::vector<Sphere> as_spheres(const std::vector<double>& x) {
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

}  // namespace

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
