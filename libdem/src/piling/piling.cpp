#include "clumpkit/dem/piling/piling.hpp"

#include "clumpkit/atomic_file.hpp"
#include "clumpkit/dem/engine/checkpoint.hpp"
#include "clumpkit/dem/engine/insertion.hpp"
#include "clumpkit/dem/engine/neighbour_list.hpp"
#include "clumpkit/dem/engine/output.hpp"
#include "clumpkit/dem/piling/piling_readout.hpp"
#include "clumpkit/dem/engine/step.hpp"
#include "clumpkit/dem/engine/time_step.hpp"
#include "clumpkit/dem/engine/world_measures.hpp"
#include "piling/piling_walls.hpp"
#include "engine/threads.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump_metrics.hpp"
#include "clumpkit/shape/size_family.hpp"
#include "piling/json_values.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>

namespace clumpkit::dem {
namespace {

constexpr int seed_material = 0, glass = 1, steel = 2;
using P = PilingProtocol;
constexpr double g = P::gravity;

ElasticProperties elastic(double G, double nu) { return {youngs_modulus(G, nu), nu}; }

// Panels: meshes 2 (left, pulled to -x) and 3 (right, to +x), each the width of the opening's half.
void open_panels(World& w, const PilingConfig& c, double t_open) {
  const double travel = 0.5 * c.L() - c.plate(), speed = c.panel_speed;
  for (int k : {2, 3}) {
    WallMotion& m = w.meshes[k].motion;
    m.velocity = {k == 2 ? -speed : speed, 0, 0};
    m.start = t_open;
    m.end = t_open + travel / speed;
    move_wall(w.meshes[k], w.time);
  }
}

World build_world(const PilingConfig& c, const shape::Clump& clump) {
  World w;
  w.threads = c.threads;
  w.materials = {{elastic(c.seed_shear_modulus, c.seed_poisson), clump.density},
                 {elastic(c.glass_shear_modulus, c.glass_poisson), P::glass_density},
                 {elastic(c.steel_shear_modulus, c.steel_poisson), P::steel_density}};
  set_interaction(w, seed_material, seed_material, c.seed_seed);
  set_interaction(w, seed_material, glass, c.seed_glass);
  set_interaction(w, seed_material, steel, c.seed_steel);
  set_interaction(w, glass, glass, {});
  set_interaction(w, steel, steel, {});
  set_interaction(w, glass, steel, {});
  w.rolling = c.rolling;
  w.gravity = {0, 0, -g};
  const double L = c.L(), W = c.W();
  w.planes = {{{0, 0, 0}, {0, 0, 1}, glass}, {{0, 0, 0}, {1, 0, 0}, glass}, {{L, 0, 0}, {-1, 0, 0}, glass},
              {{0, 0, 0}, {0, 1, 0}, glass}, {{0, W, 0}, {0, -1, 0}, glass}};
  for (const PilingWall& wall : piling_walls(c)) w.meshes.push_back(make_mesh_wall(wall.vertices, wall.triangles, steel));
  return w;
}

// Every sphere as (x, y, z, r), its body and its speed |v + w x (q d)|.
std::vector<SeedSphere> seed_spheres(const World& w) {
  std::vector<SeedSphere> rows;
  rows.reserve(w.spheres.size());
  for (const auto& s : w.spheres) {
    const Body& b = w.bodies[s.body];
    const Eigen::Vector3d d = b.q * s.offset, p = b.x + d;
    rows.push_back({{p.x(), p.y(), p.z(), s.radius}, s.body, (b.v + b.omega().cross(d)).norm()});
  }
  return rows;
}

std::vector<Eigen::Vector4d> sphere_rows(const World& w) {
  std::vector<Eigen::Vector4d> rows;
  for (const auto& s : seed_spheres(w)) rows.push_back(s.xyzr);
  return rows;
}

// One read-out during the drain: time, both angles, the fraction of seeds moving.
using Readout = ReposeResult::DrainReadout;

Readout readout_now(const PilingConfig& c, const World& w, double d_eq) {
  const RestingSpheres rest = resting_spheres(seed_spheres(w), c.moving_speed);
  ReposeResult r;
  measure_repose(c, rest.spheres, d_eq, r);
  return {w.time, r.internal.mean_deg(), r.external.mean_deg(), rest.seeds ? double(rest.moving) / rest.seeds : 0.0};
}

struct RunState {
  int phase = 0;  // 0 fill and settle, 1 drain
  double open_time = 0, bulk_density = 0, wall_seconds = 0;
  double quiet_since = -1;  // start of the current stretch below rest_speed (s)
  double max_overlap = 0;   // the largest overlap over radius seen at the checks
  int particles = 0;
  std::vector<std::string> notes;
  std::vector<Readout> readouts;  // the drain's read-outs since the panels stopped
};

void save_state(const std::filesystem::path& dir, const RunState& s) {
  nlohmann::json j{{"phase", s.phase}, {"open_time", s.open_time}, {"bulk_density", s.bulk_density},
                   {"wall_seconds", s.wall_seconds}, {"particles", s.particles}, {"notes", s.notes},
                   {"quiet_since", s.quiet_since}, {"readouts", drain_readouts_json(s.readouts)}, {"max_overlap", s.max_overlap}};
  write_file_atomically(dir / "state.json", j.dump(1) + "\n");
}

RunState load_state(const std::filesystem::path& dir) {
  std::ifstream in(dir / "state.json");
  if (!in) throw Error(fmt::format("no {} to resume from; start the run afresh first", (dir / "state.json").string()));
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    RunState s;
    s.phase = j.at("phase"), s.open_time = j.at("open_time"), s.bulk_density = j.at("bulk_density");
    s.wall_seconds = j.at("wall_seconds"), s.particles = j.at("particles"), s.quiet_since = j.at("quiet_since");
    s.notes = j.at("notes").get<std::vector<std::string>>();
    s.readouts = drain_readouts_from_json(j.at("readouts"));
    s.max_overlap = j.value("max_overlap", 0.0);
    return s;
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{} is damaged ({}); start the run afresh", (dir / "state.json").string(), e.what()));
  }
}

}  // namespace

// Both angles steady over the last converge_window, and fewer than moving_fraction of the seeds
// moving. Steady: the mean of the window's later half within converge_angle of the mean of its
// earlier half, so that an angle still drifting is not steady and one that only jitters about a
// constant value from read-out to read-out is (a large pile's external read-out moves by 1-2°
// between read-outs 0.01 s apart as single seeds roll over its flank: at scale 0.6 its range over
// 0.1 s stayed at 1.5-1.8° past t = 0.7 s, a bound on the range never ended the drain, and the
// rest rule did at 1.05 s, where the halves agreed from 0.79 s).
// An angle with no value at every read-out of the window is steady too; one missing at some is not.
bool readout_converged(const PilingConfig& c, const std::vector<ReposeResult::DrainReadout>& history) {
  if (history.empty() || history.back().moving_fraction >= c.moving_fraction) return false;
  const double t = history.back().time;
  if (history.front().time > t - c.converge_window + 1e-9) return false;  // the window is not covered yet
  const double middle = t - 0.5 * c.converge_window;
  for (auto angle : {&Readout::internal_deg, &Readout::external_deg}) {
    double sum[2] = {0, 0};
    int count[2] = {0, 0}, missing = 0, n = 0;
    for (const auto& h : history) {
      if (h.time < t - c.converge_window - 1e-9) continue;
      ++n;
      if (!std::isfinite(h.*angle)) {
        ++missing;
        continue;
      }
      const int half = h.time > middle + 1e-9 ? 1 : 0;
      sum[half] += h.*angle, ++count[half];
    }
    if (missing == n) continue;
    if (missing > 0 || count[0] < 2 || count[1] < 2) return false;
    if (std::abs(sum[1] / count[1] - sum[0] / count[0]) > c.converge_angle) return false;
  }
  return true;
}


double equivalent_diameter(const shape::Clump& clump) { return std::cbrt(6 * clump.union_unit.volume / std::numbers::pi); }

const char* drain_end_name(DrainEnd e) { return e == DrainEnd::converged ? "converged" : "rest"; }

std::vector<double> size_class_scales(double size_sd, int size_classes) {
  if (size_sd <= 0 || size_classes <= 1) return {1.0};
  std::vector<double> out;
  for (const auto& k : shape::normal_size_classes(1, size_sd, size_classes)) out.push_back(k.scale);
  return out;
}

std::vector<double> size_class_scales(const PilingConfig& c) { return size_class_scales(c.size_sd, c.size_classes); }

double ReposeSide::mean_deg() const {
  double s = 0;
  int n = 0;
  for (const SlopeFit* f : {&left, &right})
    if (std::isfinite(f->angle_deg)) s += f->angle_deg, ++n;
  return n ? s / n : NAN;
}

int ReposeSide::sides() const { return std::isfinite(left.angle_deg) + std::isfinite(right.angle_deg); }

double ReposeSide::se_deg() const {
  double v = 0;
  for (const SlopeFit* f : {&left, &right})
    if (std::isfinite(f->angle_deg)) v += f->angle_se_deg * f->angle_se_deg;
  const int n = sides();
  return n ? std::sqrt(v) / n : NAN;  // se of the mean of n independent sides
}

PilingPlan plan_piling(const PilingConfig& c, const shape::Clump& clump) {
  if (clump.spheres.empty() || !(clump.union_unit.volume > 0)) throw Error("the clump has no spheres");
  const double reach = 2 * body_template(clump).bounding_radius();  // longest extent of a seed
  if (c.W() < 1.5 * reach || c.plate() < 2 * reach || c.fill() < reach || c.L() - 2 * c.plate() < 3 * reach)
    throw Error(fmt::format("the box at scale {:g} ({:.1f} x {:.1f} x {:.1f} mm, plates {:.1f} mm, fill {:.1f} mm) is too "
                            "small for seeds {:.2f} mm long: the width must hold 1.5 seeds, the plates 2, the fill 1 "
                            "and the opening 3; raise the box scale (box.scale)",
                            c.scale, c.L() * 1e3, c.H() * 1e3, c.W() * 1e3, c.plate() * 1e3, c.fill() * 1e3, reach * 1e3));
  PilingPlan p;
  const double v = clump.union_unit.volume;
  const double needed = P::fill_fraction * c.L() * c.W() * c.fill() / v;
  if (needed < 40)
    throw Error(fmt::format("scale {:g} leaves about {:.0f} seeds in the fill; a pile needs at least 40: raise the box scale (box.scale)", c.scale,
                            needed));
  p.bodies = static_cast<int>(std::ceil(c.fill_margin * needed));
  p.insert_top = c.divider() + reach + p.bodies * v / (c.insert_fraction * c.L() * c.W());
  const double fall = std::sqrt(2 * (p.insert_top - c.divider()) / g), drop = std::sqrt(2 * c.divider() / g);
  const auto classes = size_class_scales(c);
  const double r_min = clump.min_radius() * *std::min_element(classes.begin(), classes.end());
  p.time_step = c.time_step_fraction * shape::rayleigh_time_step(r_min, clump.density, c.seed_shear_modulus, c.seed_poisson);
  p.expected_time = fall + P::settle_min + 0.1 + (0.5 * c.L() - c.plate()) / c.panel_speed + drop + 0.3;
  return p;
}

double planned_sphere_steps(const PilingPlan& plan, const shape::Clump& clump) {
  return static_cast<double>(plan.bodies) * static_cast<double>(clump.spheres.size()) * plan.expected_time / plan.time_step;
}

double estimated_pile_seconds(const PilingPlan& plan, const shape::Clump& clump, int threads) {
  // Measured on the study preset's piling deck, the machine otherwise idle (bench/RESULTS.md):
  // one thread 14.4 M sphere-steps/s at 9,000 spheres (scale 0.3: the arrays in L2) and 4.8 M/s
  // at 77,000 (a scale-0.6 pile's drain: in memory), so the rate falls as the arrays outgrow the
  // caches, as N^-0.47 between the two (N the inserted spheres), and is held at the larger pile's
  // beyond it (a scale-0.7 drain, 150,156 spheres inserted, ran at the same 4.8 M/s); the second
  // thread gave 1.53x at 9,000, 1.98x at 94,600 and 2.09x at 150,156 inserted spheres,
  // interpolated on log N between them and held beyond. Further threads at the same gain each.
  const double n = static_cast<double>(plan.bodies) * static_cast<double>(clump.spheres.size());
  constexpr double small = 9000, large = 94600, larger = 150156;  // inserted spheres of the measured piles
  const double slow_down = std::clamp(std::pow(n / small, -0.47), 4.8 / 14.4, 1.0);
  const auto along = [n](double from, double to) { return std::clamp(std::log(n / from) / std::log(to / from), 0.0, 1.0); };
  const double each_further_thread = n <= large ? 0.53 + (0.98 - 0.53) * along(small, large) : 0.98 + (1.09 - 0.98) * along(large, larger);
  const int nt = threads > 0 ? threads : omp_get_max_threads();
  return planned_sphere_steps(plan, clump) / (14.4e6 * slow_down * (1 + each_further_thread * (nt - 1)));
}

namespace {

// The seeds of a new pile, inserted above the plates (the fill phase's start).
void insert_seeds(World& w, const PilingConfig& c, const shape::Clump& clump, const PilingPlan& plan, RunState& state) {
  Insertion how;
  how.lo = {0, 0, c.divider() + P::insert_gap};
  how.hi = {c.L(), c.W(), plan.insert_top};
  how.count = plan.bodies;
  how.size_classes = size_class_scales(c);
  how.seed = c.seed;
  how.max_attempts_per_body = P::insertion_tries;
  const int got = insert_bodies(w, body_template(clump), how).inserted;
  if (got < plan.bodies) state.notes.push_back(fmt::format("only {} of {} seeds fitted the insertion region", got, plan.bodies));
}

// A pile's state where it stopped: state.json, the checkpoint (the run stops at the first check,
// every simulated millisecond, past max_time), the panels moving again if they had opened.
void resume_pile(World& w, const PilingConfig& c, const std::filesystem::path& dir, const std::string& owner, RunState& state,
                 RunCursor& cursor) {
  if (dir.empty()) throw Error("resuming needs an output directory");
  state = load_state(dir);
  read_checkpoint(dir / "checkpoint.bin", w, cursor, owner, c.max_time + 2 * P::rest_check_every);
  if (state.phase == 1) open_panels(w, c, state.open_time);
}

// The blow-up limit on overlap / radius: a seed of the smallest class landing on its smallest
// sphere after the longer of the two falls (insertion to plates, plates to floor) sets it
// (time_step.hpp).
struct OverlapLimit {
  double landing = 0;  // m/s
  double limit = 0;
};

OverlapLimit pile_overlap_limit(const World& w, const PilingConfig& c, const shape::Clump& clump, const PilingPlan& plan) {
  const auto classes = size_class_scales(c);
  const double s_min = *std::min_element(classes.begin(), classes.end());
  OverlapLimit o;
  o.landing = std::sqrt(2 * g * std::max(plan.insert_top - c.divider(), c.divider()));
  o.limit = overlap_limit(P::overlap_limit, body_template(clump).mass * s_min * s_min * s_min, clump.min_radius() * s_min,
                          w.materials[seed_material].elastic, o.landing);
  return o;
}

void check_not_blown_up(const World& w, const PilingConfig& c, double limit) {
  bool finite = true;
  for (const auto& b : w.bodies) finite = finite && b.x.allFinite() && b.v.allFinite();
  if (finite && !(w.max_overlap_ratio > limit)) return;
  throw Error(fmt::format("the piling run blew up at t = {:.4g} s ({}); lower simulation.time_step_fraction (now {:g}; try {:g}) "
                          "or raise seed.shear_modulus (now {:.3g} Pa; try {:.3g})", w.time,
                          finite ? fmt::format("overlap beyond {:.0f} % of a radius", 100 * limit) : "a non-finite state",
                          c.time_step_fraction, 0.5 * c.time_step_fraction, c.seed_shear_modulus, 4 * c.seed_shear_modulus));
}

// Strike off the settled fill: a body with any sphere centre above the fill height goes (as
// LIGGGHTS' delete_atoms); the fill's bulk density is taken, and the panels start to open.
void strike_and_open(World& w, const PilingConfig& c, double d_eq, RunState& state) {
  std::vector<char> drop(w.bodies.size(), 0);
  const double level = c.divider() + c.fill();
  const auto rows = sphere_rows(w);
  const double bin = d_eq;
  const auto top = surface_profile(rows, 0, c.L(), bin, c.divider(), INFINITY);
  const bool gaps = top.size() < static_cast<std::size_t>(std::max(1.0, std::floor(c.L() / bin)));  // an empty bin
  double low = gaps ? c.divider() : INFINITY;
  for (const auto& p : top) low = std::min(low, p.z);
  if (low < level)
    state.notes.push_back(fmt::format("the fill reached only {:.1f} mm of the {:.1f} mm strike level somewhere: the struck "
                                      "fill is short of seeds; raise simulation.fill_margin",
                                      (low - c.divider()) * 1e3, c.fill() * 1e3));
  for (const auto& s : w.spheres) {
    const Body& b = w.bodies[s.body];
    if ((b.x + b.q * s.offset).z() > level) drop[s.body] = 1;
  }
  remove_bodies(w, drop);
  double mass = 0;
  for (const auto& b : w.bodies) mass += b.mass;
  state.particles = static_cast<int>(w.bodies.size());
  state.bulk_density = mass / (c.L() * c.W() * c.fill());
  state.phase = 1;
  state.open_time = w.time;
  open_panels(w, c, w.time);
  state.quiet_since = -1;
}

// On a check step of the drain: "converged" when the read-out (taken every readout_every steps
// once the panels have stopped at `opened`) has converged, "rest" when the seeds are at rest
// (either rule: a charge at rest cannot change its angles any more), else nothing.
const char* drain_ended(const World& w, const PilingConfig& c, RunState& state, double opened, long readout_every, bool quiet,
                        double d_eq) {
  if (c.drain_end == DrainEnd::converged && w.time > opened && std::llround(w.time / w.dt) % readout_every == 0) {
    state.readouts.push_back(readout_now(c, w, d_eq));
    if (readout_converged(c, state.readouts)) return "converged";
  }
  if (w.time > opened + P::drain_min && quiet) return "rest";
  return nullptr;
}

// What the run ended with, read out: both angles from the final state, and the run's record.
ReposeResult pile_result(const World& w, const PilingConfig& c, const shape::Clump& clump, const RunState& state, const OverlapLimit& o,
                         bool rested, const std::string& ended, double d_eq) {
  ReposeResult r;
  r.notes = state.notes;
  if (!rested)
    r.notes.push_back(fmt::format("stopped at max_time {:g} s before the {} (rms speed {:.3g} m/s)", c.max_time,
                                  c.drain_end == DrainEnd::converged ? "read-out converged" : "seeds came to rest", rms_speed(w)));
  read_out(c, seed_spheres(w), d_eq, r);
  r.drain_end = ended;
  r.max_overlap = state.max_overlap;
  if (state.max_overlap > P::overlap_limit)
    r.notes.push_back(fmt::format("the largest overlap was {:.0f} % of a sphere's radius (seeds landing at up to {:.2f} m/s; this run's limit "
                                  "{:.0f} %): Hertz's law is rough there; a stiffer seed (seed.shear_modulus, now {:.3g} Pa) keeps contacts "
                                  "smaller (docs/piling.md: the angles did not move with a four times stiffer seed)",
                                  100 * state.max_overlap, o.landing, 100 * o.limit, c.seed_shear_modulus));
  r.drain_readouts = state.readouts;
  r.bulk_density = state.bulk_density;
  r.solid_fraction = state.bulk_density / clump.density;
  r.particles = state.particles;
  r.spheres = static_cast<int>(w.spheres.size());
  r.simulated_seconds = w.time;
  r.time_step = w.dt;
  r.open_time = state.open_time;
  r.came_to_rest = rested;
  return r;
}

}  // namespace

// The phases: fill (insert, fall, settle), strike off, open the panels, drain until the
// read-out converges or the seeds rest, read out. Checked every simulated millisecond.
ReposeResult run_piling(const PilingConfig& c, const shape::Clump& clump, const PilingControl& control) {
  const PilingPlan plan = plan_piling(c, clump);
  World w = build_world(c, clump);
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  const bool files = !control.dir.empty();
  if (files) std::filesystem::create_directories(control.dir);
  const auto checkpoint = control.dir / "checkpoint.bin";
  const std::string owner = piling_fingerprint(c, clump);
  RunState state;
  RunCursor cursor;
  if (control.resume) resume_pile(w, c, control.dir, owner, state, cursor);
  else insert_seeds(w, c, clump, plan, state);
  w.dt = plan.time_step;
  std::optional<FrameSeries> frames;
  if (files && control.frames) {
    std::filesystem::create_directories(control.dir / "frames");
    frames.emplace(control.dir / "frames", "frame", cursor.frame_times);
  }
  const double wall_before = state.wall_seconds;
  const auto save = [&] {
    if (!files) return;
    if (frames) cursor.frame_times = frames->times();
    state.wall_seconds = wall_before + elapsed();
    write_checkpoint(checkpoint, w, cursor, owner);
    save_state(control.dir, state);
  };
  const double fall = std::sqrt(2 * (plan.insert_top - c.divider()) / g);
  const double open_duration = (0.5 * c.L() - c.plate()) / c.panel_speed;
  const int check_every = std::max(1, static_cast<int>(P::rest_check_every / w.dt));  // every simulated millisecond
  const long readout_every = check_every * std::max(1L, std::lround(c.readout_every / (check_every * w.dt)));  // on a check step
  const double d_eq = equivalent_diameter(clump);
  const OverlapLimit limit = pile_overlap_limit(w, c, clump, plan);
  std::string ended = "max_time";
  bool rested = false;
  for (;;) {
    if (w.time >= cursor.next_output - 0.5 * w.dt) {
      if (frames) frames->write(w);
      cursor.next_output += c.frame_every;
      save();
    }
    step(w);
    if (std::llround(w.time / w.dt) % check_every) continue;  // on the run's own step count, so a resume checks alike
    check_not_blown_up(w, c, limit.limit);
    state.max_overlap = std::max(state.max_overlap, w.max_overlap_ratio);
    const double v = rms_speed(w);
    if (v >= c.rest_speed) state.quiet_since = -1;
    else if (state.quiet_since < 0) state.quiet_since = w.time;
    const bool quiet = state.quiet_since >= 0 && w.time - state.quiet_since >= P::settle_window;
    if (control.progress)
      control.progress({state.phase == 0 ? "fill" : "drain", w.time, plan.expected_time, v, wall_before + elapsed()});
    if (state.phase == 0) {
      const bool settled = w.time > fall + P::settle_min && quiet;
      if (!settled && w.time < 0.5 * c.max_time) continue;
      if (!settled) state.notes.push_back(fmt::format("the fill had not settled at t = {:.2f} s (rms speed {:.3g} m/s); struck off anyway", w.time, v));
      strike_and_open(w, c, d_eq, state);
      save();
      continue;
    }
    if (const char* end = drain_ended(w, c, state, state.open_time + open_duration, readout_every, quiet, d_eq)) {
      rested = true, ended = end;
      break;
    }
    if (w.time > c.max_time) break;
  }
  if (frames) frames->write(w);
  save();
  if (files) write_file_atomically(control.dir / "final.vtp", spheres_vtp(w));  // the last state, for `clumpkit repose`
  ReposeResult r = pile_result(w, c, clump, state, limit, rested, ended, d_eq);
  r.wall_seconds = wall_before + elapsed();
  return r;
}

}  // namespace clumpkit::dem
