#include "clumpkit/shape/fit_clump.hpp"

#include "../mesh_oracle.hpp"
#include "../random.hpp"
#include "../surface_samples.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/mesh_health.hpp"
#include "clumpkit/shape/mesh_properties.hpp"
#include "clumpkit/shape/mesh_split.hpp"
#include "fit_objective.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlopt.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <future>
#include <mutex>
#include <thread>
#include <cmath>
#include <numbers>

namespace clumpkit::shape {

namespace {

using Clock = std::chrono::steady_clock;
constexpr int max_spheres = 1000;
constexpr double mm = 1e-3;

struct Candidate {
  Eigen::Vector3d centre;
  double radius;  // the largest ball at centre within the containment tolerance
};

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

// Containment as an exterior penalty: no surface sample q may lie deeper than tol inside a
// sphere, P = sum_i sum_q max(0, r_i - |c_i - q| - tol)^2 / (M r_eq^2). It is smooth (C^1),
// unbiased, and zero exactly when every sphere is inside the sampled surface.
double containment_penalty(const std::vector<Eigen::Vector3d>& surface, double tol, double r_eq, const double* x,
                           std::size_t dim, double* grad) {
  const double k = 1.0 / (surface.size() * r_eq * r_eq);
  double p = 0;
  for (std::size_t i = 0; i < dim / 4; ++i) {
    const Eigen::Vector3d c(x[4 * i], x[4 * i + 1], x[4 * i + 2]);
    const double reach = x[4 * i + 3] - tol;
    if (reach <= 0) continue;
    for (const auto& q : surface) {
      const Eigen::Vector3d d = c - q;
      const double d2 = d.squaredNorm();
      if (d2 >= reach * reach) continue;
      const double dist = std::sqrt(d2), g = reach - dist;
      p += k * g * g;
      if (!grad) continue;
      grad[4 * i + 3] += 2 * k * g;
      if (dist > 0)
        for (int a = 0; a < 3; ++a) grad[4 * i + a] -= 2 * k * g * d[a] / dist;
    }
  }
  return p;
}

// Lloyd's k-means on the inside samples (k-means++ seeding): n evenly spread centres.
std::vector<Eigen::Vector3d> kmeans_centres(const std::vector<Eigen::Vector3d>& pts, int n, Random& rng) {
  std::vector<Eigen::Vector3d> c{pts[static_cast<std::size_t>(rng.uniform() * pts.size()) % pts.size()]};
  std::vector<double> d2(pts.size(), 1e300);
  while (static_cast<int>(c.size()) < n) {
    double total = 0;
    for (std::size_t k = 0; k < pts.size(); ++k) total += d2[k] = std::min(d2[k], (pts[k] - c.back()).squaredNorm());
    double pick = rng.uniform() * total;
    std::size_t k = 0;
    while (k + 1 < pts.size() && (pick -= d2[k]) > 0) ++k;
    c.push_back(pts[k]);
  }
  std::vector<int> owner(pts.size());
  for (int it = 0; it < 20; ++it) {
    for (std::size_t k = 0; k < pts.size(); ++k) {
      double best = 1e300;
      for (int j = 0; j < n; ++j)
        if (const double e = (pts[k] - c[j]).squaredNorm(); e < best) best = e, owner[k] = j;
    }
    std::vector<Eigen::Vector3d> sum(n, Eigen::Vector3d::Zero());
    std::vector<int> count(n, 0);
    for (std::size_t k = 0; k < pts.size(); ++k) sum[owner[k]] += pts[k], ++count[owner[k]];
    for (int j = 0; j < n; ++j)
      if (count[j] > 0) c[j] = sum[j] / count[j];
  }
  return c;
}

}  // namespace

struct ClumpFitter::Impl {
  FitOptions options;
  Mesh mesh;
  MeshProperties props;
  std::unique_ptr<MeshOracle> oracle;
  fit::ObjectiveData data;
  std::vector<Candidate> candidates;
  std::vector<std::vector<std::uint64_t>> covers;  // candidate -> bitset over coverage samples
  std::vector<Eigen::Vector3d> coverage_points;  // inside samples behind the bitsets
  std::vector<Eigen::Vector3d> inside_points;  // volume samples inside the mesh
  double sample_spacing = 0;
  double max_inscribed = 0;
  bool radius_given = false;       // options.min_radius set by the caller
  double default_min_radius = 0;   // T/4
  double floor_radius = 0;         // no candidate ball is smaller
  mutable std::mutex progress_lock;  // the starts run on threads of their own: one report at a time

  // Candidate balls of at least radius r.
  std::size_t candidates_from(double r) const {
    return static_cast<std::size_t>(std::count_if(candidates.begin(), candidates.end(),
                                                  [r](const Candidate& c) { return c.radius >= r; }));
  }
};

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
  const double T = I.props.dimensions.thickness, r_eq = I.props.equivalent_diameter / 2;
  I.radius_given = I.options.min_radius > 0;
  I.default_min_radius = 0.25 * T;
  if (I.options.containment_tolerance <= 0) I.options.containment_tolerance = 0.01 * r_eq;
  if (I.radius_given && I.options.min_radius > 0.5 * T)
    throw Error(fmt::format("minimum radius {:.4g} mm is more than half the mesh thickness (T = {:.4g} mm): no such "
                            "sphere fits; use a minimum radius below {:.4g} mm",
                            I.options.min_radius / mm, T / mm, 0.5 * T / mm));
  if (!(I.options.min_reach >= 0 && I.options.min_reach <= 1))
    throw Error(fmt::format("the minimum reach must lie in [0, 1] (got {})", I.options.min_reach));
  if (I.options.volume_samples < 1000 || I.options.surface_samples < 100)
    throw Error("use at least 1000 volume samples and 100 surface samples");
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
  I.floor_radius = I.radius_given ? I.options.min_radius : std::min(I.default_min_radius, 2 * I.sample_spacing);

  // Candidate balls: inside samples with their inscribed radius, thinned to about 3000.
  std::vector<std::size_t> inside;
  for (std::size_t k = 0; k < d.points.size(); ++k)
    if (d.label[k] > 0) inside.push_back(k);
  for (std::size_t k : inside) I.inside_points.push_back(d.points[k]);
  if (inside.empty()) throw Error("no sample fell inside the mesh: it is too thin to fit; check its units");
  const std::size_t stride = std::max<std::size_t>(1, inside.size() / 3000);
  for (std::size_t k = 0; k < inside.size(); k += stride) {
    const Eigen::Vector3d c = d.points[inside[k]];
    const double r = I.oracle->signed_distance(c) + I.options.containment_tolerance;
    I.max_inscribed = std::max(I.max_inscribed, r);
    if (r >= I.floor_radius) I.candidates.push_back({c, r});
  }
  if (I.candidates.empty())
    throw Error(I.radius_given
                    ? fmt::format("no sphere of radius {:.4g} mm fits inside the mesh (largest inscribed radius found: "
                                  "{:.4g} mm); lower --min-radius",
                                  I.options.min_radius / mm, I.max_inscribed / mm)
                    : fmt::format("no sphere of radius {:.4g} mm (two volume-sample spacings) fits inside the mesh "
                                  "(largest inscribed radius found: {:.4g} mm): the mesh is thin for its samples; "
                                  "raise --volume-samples",
                                  I.floor_radius / mm, I.max_inscribed / mm));
  // Coverage bitsets over a subset of the inside samples.
  const std::size_t cstride = std::max<std::size_t>(1, inside.size() / 8000);
  std::vector<Eigen::Vector3d> cov;
  for (std::size_t k = 0; k < inside.size(); k += cstride) cov.push_back(d.points[inside[k]]);
  I.coverage_points = cov;
  const std::size_t words = (cov.size() + 63) / 64;
  I.covers.assign(I.candidates.size(), std::vector<std::uint64_t>(words, 0));
  for (std::size_t c = 0; c < I.candidates.size(); ++c) {
    const double r2 = I.candidates[c].radius * I.candidates[c].radius;
    for (std::size_t s = 0; s < cov.size(); ++s)
      if ((cov[s] - I.candidates[c].centre).squaredNorm() <= r2) I.covers[c][s / 64] |= std::uint64_t(1) << (s % 64);
  }
}

ClumpFitter::~ClumpFitter() = default;

const FitOptions& ClumpFitter::options() const { return impl_->options; }
const Mesh& ClumpFitter::mesh() const { return impl_->mesh; }

double ClumpFitter::reach(double radius) const {
  const Impl& I = *impl_;
  std::vector<std::uint64_t> covered(I.covers.front().size(), 0);
  for (std::size_t c = 0; c < I.candidates.size(); ++c)
    if (I.candidates[c].radius >= radius)
      for (std::size_t w = 0; w < covered.size(); ++w) covered[w] |= I.covers[c][w];
  long n = 0;
  for (auto w : covered) n += std::popcount(w);
  return static_cast<double>(n) / static_cast<double>(I.coverage_points.size());
}

double ClumpFitter::min_radius_for(int spheres) const {
  const Impl& I = *impl_;
  if (I.radius_given) return I.options.min_radius;
  const std::size_t n = static_cast<std::size_t>(std::max(spheres, 1));
  double r = I.default_min_radius;
  while ((I.candidates_from(r) < n || reach(r) < I.options.min_reach) && r > I.floor_radius)
    r = std::max(I.floor_radius, 0.8 * r);
  return r;
}

namespace {

// Greedy: n times, the candidate ball that covers the most not-yet-covered samples.
std::vector<double> greedy_start(const std::vector<Candidate>& candidates,
                                 const std::vector<std::vector<std::uint64_t>>& covers, int n, double min_radius) {
  std::vector<std::uint64_t> covered(covers.front().size(), 0);
  std::vector<char> used(candidates.size(), 0);
  std::vector<double> x;
  for (int s = 0; s < n; ++s) {
    std::size_t best = 0;
    long best_gain = -1;
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      if (used[c] || candidates[c].radius < min_radius) continue;
      long gain = 0;
      for (std::size_t w = 0; w < covered.size(); ++w) gain += std::popcount(covers[c][w] & ~covered[w]);
      if (gain > best_gain || (gain == best_gain && candidates[c].radius > candidates[best].radius)) {
        best_gain = gain;
        best = c;
      }
    }
    used[best] = 1;
    for (std::size_t w = 0; w < covered.size(); ++w) covered[w] |= covers[best][w];
    const Candidate& c = candidates[best];
    x.insert(x.end(), {c.centre.x(), c.centre.y(), c.centre.z(), c.radius});
  }
  return x;
}

// Moves c inward until a ball of radius r_min at c sticks out by at most tol (signed distance
// sd(c) >= r_min - tol): steps along the distance gradient, else the nearest candidate centre
// that holds r_min. Returns whether c moved.
bool move_inward(const MeshOracle& oracle, const std::vector<Candidate>& candidates, double r_min, double tol,
                 Eigen::Vector3d& c) {
  Eigen::Vector3d g;
  double sd = oracle.signed_distance(c, &g);
  if (sd + tol >= r_min) return false;
  const Eigen::Vector3d start = c;
  for (int step = 0; step < 20 && sd + tol < r_min; ++step) {
    c += (r_min - tol - sd + 1e-3 * tol) * g;
    sd = oracle.signed_distance(c, &g);
  }
  if (sd + tol >= r_min) return true;
  double best = 1e300;
  for (const Candidate& k : candidates)
    if (k.radius >= r_min)
      if (const double d = (k.centre - start).squaredNorm(); d < best) best = d, c = k.centre;
  return true;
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

}  // namespace

// Runs the smoothing stages from x (in place); returns the stage records.
std::vector<FitStage> ClumpFitter::optimise(std::vector<double>& x, const std::vector<double>& lower,
                                            const std::vector<double>& upper, int start, int first_stage) const {
  const Impl& I = *impl_;
  const int n = static_cast<int>(x.size() / 4);
  struct Context {
    const fit::ObjectiveData* data;
    bool contain = false;
    double tolerance = 0, eps = 0, penalty = 0;
    int evaluations = 0, stage = 0, stages = 0, n = 0, start = 0;
    const FitOptions* options;
    std::mutex* progress_lock;
    nlopt_opt opt = nullptr;  // the stage's optimiser, for a stop
    bool stopped = false;
  };
  const double h = I.sample_spacing;
  const std::vector<double> eps_stages = edge_stages(h);  // half-width of the soft ball's edge
  const double penalty_stages[] = {1e2, 1e3, 1e4};  // weight of the containment penalty
  const int stage_count = static_cast<int>(eps_stages.size());
  const bool inside = I.options.containment == Containment::inside;
  Context ctx{&I.data,  inside, I.options.containment_tolerance, 0, 0, 0, 0, stage_count, n, start, &I.options,
              &I.progress_lock};
  const auto objective = [](unsigned dimension, const double* xv, double* grad, void* data) -> double {
    auto* c = static_cast<Context*>(data);
    const std::vector<double> xs(xv, xv + dimension);
    const fit::ObjectiveTerms t = fit::evaluate_objective(*c->data, c->eps, xs, grad);
    double total = t.total();
    if (c->contain) {
      std::vector<double> g(grad ? dimension : 0, 0.0);
      const double p = containment_penalty(c->data->surface, c->tolerance, c->data->r_eq, xv, dimension,
                                           grad ? g.data() : nullptr);
      total += c->penalty * p;
      for (std::size_t j = 0; j < g.size(); ++j) grad[j] += c->penalty * g[j];
    }
    ++c->evaluations;
    if (c->options->progress && c->evaluations % 25 == 0) {
      const std::lock_guard lock(*c->progress_lock);
      c->options->progress({c->n, c->start, c->stage + 1, c->stages, c->evaluations, total, 1 - t.volume});
    }
    if (c->options->stop && c->evaluations % 25 == 0 && c->options->stop()) {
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
    nlopt_set_lower_bounds(opt, lower.data());
    nlopt_set_upper_bounds(opt, upper.data());
    nlopt_set_min_objective(opt, objective, &ctx);
    nlopt_set_ftol_rel(opt, s + 1 < stage_count ? 1e-5 : 1e-7);
    nlopt_set_maxeval(opt, I.options.max_evaluations);
    ctx.opt = opt;
    double f = 0;
    const nlopt_result status = nlopt_optimize(opt, x.data(), &f);
    nlopt_destroy(opt);
    if (ctx.stopped) throw Stopped(fmt::format("the fit of {} spheres was stopped", n));
    if (status < 0 && status != NLOPT_ROUNDOFF_LIMITED)
      throw Error(fmt::format("the optimiser failed at stage {} (NLopt status {}); try another --seed", s + 1,
                              static_cast<int>(status)));
    stages.push_back({ctx.eps, ctx.evaluations - before, f, std::chrono::duration<double>(Clock::now() - ts).count()});
  }
  return stages;
}

FitResult ClumpFitter::fit(int n) const {
  const Impl& I = *impl_;
  if (n < 1 || n > max_spheres)
    throw Error(fmt::format("sphere count {} is out of range; use 1 to {}", n, max_spheres));
  const double r_min = min_radius_for(n);
  if (const std::size_t room = I.candidates_from(r_min); static_cast<std::size_t>(n) > room)
    throw Error(I.radius_given
                    ? fmt::format("{} spheres do not fit: only {} candidate positions inside the mesh hold a sphere of "
                                  "the minimum radius {:.4g} mm; use fewer spheres or a smaller minimum radius (0, "
                                  "the default, has it chosen for N)",
                                  n, room, r_min / mm)
                    : fmt::format("{} spheres do not fit: only {} candidate positions inside the mesh even at the "
                                  "smallest radius the samples resolve ({:.4g} mm); use fewer spheres or more "
                                  "volume samples",
                                  n, room, r_min / mm));
  const auto t0 = Clock::now();
  FitResult result;
  result.min_radius = r_min;
  result.default_min_radius = I.radius_given ? r_min : I.default_min_radius;
  result.containment_tolerance = I.options.containment_tolerance;
  if (I.options.containment == Containment::inside) result.reach = reach(r_min);

  // Bounds: centres in the mesh box, radii between the minimum and the largest inscribed.
  const Bounds b = I.oracle->box();
  const std::size_t dim = 4 * static_cast<std::size_t>(n);
  std::vector<double> lower(dim), upper(dim);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) lower[4 * i + k] = b.lo[k], upper[4 * i + k] = b.hi[k];
    lower[4 * i + 3] = r_min;
    upper[4 * i + 3] = std::max(r_min * 1.0001, 1.05 * I.max_inscribed);
  }
  const auto clamped = [&](std::vector<double> x) {
    for (std::size_t k = 0; k < dim; ++k) x[k] = std::clamp(x[k], lower[k], upper[k]);
    return x;
  };

  // Two starts: the greedy cover, and k-means centres with their inscribed radii.
  std::vector<std::vector<double>> starts{clamped(greedy_start(I.candidates, I.covers, n, r_min))};
  {
    Random rng(I.options.seed + static_cast<std::uint64_t>(n));
    std::vector<double> x;
    for (const auto& c : kmeans_centres(I.inside_points, n, rng)) {
      const double r = I.oracle->signed_distance(c) + I.options.containment_tolerance;
      x.insert(x.end(), {c.x(), c.y(), c.z(), r});
    }
    starts.push_back(clamped(x));
  }
  const double eps_final = I.sample_spacing;
  const auto final_objective = [&](const std::vector<double>& x) {
    return fit::evaluate_objective(I.data, eps_final, x, nullptr).total() +
           (I.options.containment == Containment::inside
                ? 1e4 * containment_penalty(I.data.surface, I.options.containment_tolerance, I.data.r_eq, x.data(),
                                            dim, nullptr)
                : 0.0);
  };
  // The starts are independent: each runs on a thread of its own (up to options.threads), and
  // the better is kept in start order, so the result does not depend on the thread count.
  struct Refined {
    std::vector<double> x;
    std::vector<FitStage> stages;
    double objective = 0;
  };
  const auto refine = [&](std::size_t s) {
    Refined r{starts[s], {}, 0};
    r.stages = optimise(r.x, lower, upper, static_cast<int>(s) + 1, 0);
    r.objective = final_objective(r.x);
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

  // Relocation: spheres that cover almost nothing on their own (buried in others, so without
  // gradient) move to the candidate ball that covers the most of what is still empty; the
  // move is kept only when the re-optimised objective is lower.
  for (int round = 0; round < I.options.relocation_rounds && n > 1; ++round) {
    const std::size_t words = I.covers.front().size();
    std::vector<int> owners(I.coverage_points.size(), 0), sole(I.coverage_points.size(), -1);
    for (std::size_t k = 0; k < I.coverage_points.size(); ++k)
      for (int i = 0; i < n; ++i)
        if ((I.coverage_points[k] - Eigen::Vector3d(best_x[4 * i], best_x[4 * i + 1], best_x[4 * i + 2])).squaredNorm() <=
            best_x[4 * i + 3] * best_x[4 * i + 3])
          ++owners[k], sole[k] = i;
    std::vector<int> unique(n, 0);
    for (std::size_t k = 0; k < owners.size(); ++k)
      if (owners[k] == 1) ++unique[sole[k]];
    const int moves = std::max(1, n / 10);
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return unique[a] < unique[b]; });
    std::vector<double> x = best_x;
    std::vector<std::uint64_t> covered(words, 0);
    std::vector<char> moving(n, 0);
    for (int m = 0; m < moves; ++m) moving[order[m]] = 1;
    for (std::size_t k = 0; k < owners.size(); ++k)
      for (int i = 0; i < n; ++i)
        if (!moving[i] &&
            (I.coverage_points[k] - Eigen::Vector3d(x[4 * i], x[4 * i + 1], x[4 * i + 2])).squaredNorm() <=
                x[4 * i + 3] * x[4 * i + 3]) {
          covered[k / 64] |= std::uint64_t(1) << (k % 64);
          break;
        }
    for (int m = 0; m < moves; ++m) {
      std::size_t pick = 0;
      long gain_best = -1;
      for (std::size_t c = 0; c < I.candidates.size(); ++c) {
        if (I.candidates[c].radius < r_min) continue;
        long gain = 0;
        for (std::size_t w = 0; w < words; ++w) gain += std::popcount(I.covers[c][w] & ~covered[w]);
        if (gain > gain_best) gain_best = gain, pick = c;
      }
      for (std::size_t w = 0; w < words; ++w) covered[w] |= I.covers[pick][w];
      const Candidate& c = I.candidates[pick];
      const int i = order[m];
      x[4 * i] = c.centre.x(), x[4 * i + 1] = c.centre.y(), x[4 * i + 2] = c.centre.z();
      x[4 * i + 3] = std::clamp(c.radius, lower[4 * i + 3], upper[4 * i + 3]);
    }
    auto stages = optimise(x, lower, upper, 3 + round, 1);
    for (const auto& st : stages) result.evaluations += st.evaluations;
    const double f = final_objective(x);
    ++result.relocation_rounds;
    if (f >= best) break;
    best = f;
    best_x = x;
    ++result.relocations_kept;
  }
  result.objective = best;
  for (int i = 0; i < n; ++i)
    result.spheres.push_back({{best_x[4 * i], best_x[4 * i + 1], best_x[4 * i + 2]}, best_x[4 * i + 3]});

  // Enforce containment exactly: shrink a sphere that still sticks out past the tolerance; one
  // that would have to shrink below the minimum radius moves inward first.
  if (I.options.containment == Containment::inside)
    for (auto& s : result.spheres) {
      const double tol = I.options.containment_tolerance;
      if (move_inward(*I.oracle, I.candidates, r_min, tol, s.centre)) ++result.centres_moved;
      s.radius = std::min(s.radius, I.oracle->signed_distance(s.centre) + tol);
    }
  result.max_protrusion = std::max(0.0, max_protrusion(*I.oracle, result.spheres));
  result.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  const double h = I.sample_spacing;
  result.algorithm = fmt::format(
      "two starts (greedy maximal inscribed balls by newly covered volume; k-means centres with inscribed radii), "
      "each NLopt L-BFGS on 4N parameters{}; then up to {} relocation rounds (the N/10 spheres covering least on "
      "their own moved to the emptiest candidate ball, kept when the objective falls); objective smooth |C xor T|/|T| + {:g} mean d^2/r_eq^2 + {:g} "
      "||G_C - G_T||^2/||G_T||^2 on {} volume and {} surface samples; soft-ball edge half-width eps {:.3g} m by stage; best start kept",
      I.options.containment == Containment::inside
          ? " with containment (no surface sample deeper than tol inside a sphere) as a growing exterior penalty "
            "(1e2, 1e3, 1e4), then exact projection on the mesh distance"
          : "",
      I.options.relocation_rounds, I.options.waviness_weight, I.options.inertia_weight, I.data.points.size(), I.data.surface.size(), fmt::join(edge_stages(h), ", "));
  return result;
}

FitResult fit_clump(const Mesh& mesh, int spheres, const FitOptions& options) {
  return ClumpFitter(mesh, options).fit(spheres);
}

}  // namespace clumpkit::shape
