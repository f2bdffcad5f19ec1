#include "clumpkit/dem/piling.hpp"

#include "clumpkit/atomic_file.hpp"
#include "clumpkit/dem/checkpoint.hpp"
#include "clumpkit/dem/insertion.hpp"
#include "clumpkit/dem/output.hpp"
#include "clumpkit/dem/step.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump_metrics.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <fstream>
#include <numbers>

namespace clumpkit::dem {
namespace {

constexpr int seed_material = 0, glass = 1, steel = 2;
constexpr double g = 9.81;
constexpr double fill_fraction = 0.5;    // solid fraction the struck fill is planned for (measured 0.44-0.5 in the small box)
constexpr double insert_fraction = 0.12;  // solid fraction of the insertion region (random trials jam above ~0.2)
constexpr double rest_window = 0.05;      // s the motion must stay below rest_speed

ElasticProperties elastic(double G, double nu) { return {2 * G * (1 + nu), nu}; }

// A horizontal rectangle [x0, x1] x [0, W] at height z, two triangles.
MeshWall rectangle(double x0, double x1, double W, double z, int material) {
  return make_mesh_wall({{x0, 0, z}, {x1, 0, z}, {x1, W, z}, {x0, W, z}}, {{{0, 1, 2}}, {{0, 2, 3}}}, material);
}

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
                 {elastic(c.glass_shear_modulus, c.glass_poisson), 2500},
                 {elastic(c.steel_shear_modulus, c.steel_poisson), 7850}};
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
  const double z = c.divider(), a = c.plate();
  w.meshes = {rectangle(0, a, W, z, steel), rectangle(L - a, L, W, z, steel),
              rectangle(a, 0.5 * L, W, z - c.panel_gap, steel), rectangle(0.5 * L, L - a, W, z - c.panel_gap, steel)};
  return w;
}

double rms_speed(const World& w) {
  double m = 0;
  for (const auto& b : w.bodies) m += b.mass;
  return m > 0 ? std::sqrt(2 * kinetic_energy(w) / m) : 0;
}

std::vector<Eigen::Vector4d> sphere_rows(const World& w) {
  std::vector<Eigen::Vector4d> rows;
  rows.reserve(w.spheres.size());
  for (const auto& s : w.spheres) {
    const Body& b = w.bodies[s.body];
    const Eigen::Vector3d p = b.x + b.q * s.offset;
    rows.emplace_back(p.x(), p.y(), p.z(), s.radius);
  }
  return rows;
}


struct RunState {
  int phase = 0;  // 0 fill and settle, 1 drain
  double open_time = 0, bulk_density = 0, wall_seconds = 0;
  double quiet_since = -1;  // start of the current stretch below rest_speed (s)
  int particles = 0;
  std::vector<std::string> notes;
};

void save_state(const std::filesystem::path& dir, const RunState& s) {
  nlohmann::json j{{"phase", s.phase}, {"open_time", s.open_time}, {"bulk_density", s.bulk_density},
                   {"wall_seconds", s.wall_seconds}, {"particles", s.particles}, {"notes", s.notes},
                   {"quiet_since", s.quiet_since}};
  write_file_atomically(dir / "state.json", j.dump(1) + "\n");
}

RunState load_state(const std::filesystem::path& dir) {
  std::ifstream in(dir / "state.json");
  if (!in) throw Error(fmt::format("no {} to resume from; run without --resume first", (dir / "state.json").string()));
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    RunState s;
    s.phase = j.at("phase"), s.open_time = j.at("open_time"), s.bulk_density = j.at("bulk_density");
    s.wall_seconds = j.at("wall_seconds"), s.particles = j.at("particles"), s.quiet_since = j.at("quiet_since");
    s.notes = j.at("notes").get<std::vector<std::string>>();
    return s;
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{} is damaged ({}); run without --resume", (dir / "state.json").string(), e.what()));
  }
}

}  // namespace

double profile_bin(const shape::Clump& clump) { return 0.5 * std::cbrt(6 * clump.union_unit.volume / std::numbers::pi); }

double ReposeSide::mean_deg() const {
  double s = 0;
  int n = 0;
  for (const SlopeFit* f : {&left, &right})
    if (std::isfinite(f->angle_deg)) s += f->angle_deg, ++n;
  return n ? s / n : NAN;
}

PilingPlan plan_piling(const PilingConfig& c, const shape::Clump& clump) {
  if (clump.spheres.empty() || !(clump.union_unit.volume > 0)) throw Error("the clump has no spheres");
  const double reach = 2 * body_template(clump).bounding_radius();  // longest extent of a seed
  if (c.W() < 1.5 * reach || c.plate() < 2 * reach || c.fill() < reach || c.L() - 2 * c.plate() < 3 * reach)
    throw Error(fmt::format("the box at scale {:g} ({:.1f} x {:.1f} x {:.1f} mm, plates {:.1f} mm, fill {:.1f} mm) is too "
                            "small for seeds {:.2f} mm long: the width must hold 1.5 seeds, the plates 2, the fill 1 "
                            "and the opening 3; raise --scale",
                            c.scale, c.L() * 1e3, c.H() * 1e3, c.W() * 1e3, c.plate() * 1e3, c.fill() * 1e3, reach * 1e3));
  PilingPlan p;
  const double v = clump.union_unit.volume;
  const double needed = fill_fraction * c.L() * c.W() * c.fill() / v;
  if (needed < 40)
    throw Error(fmt::format("scale {:g} leaves about {:.0f} seeds in the fill; a pile needs at least 40: raise --scale", c.scale,
                            needed));
  p.bodies = static_cast<int>(std::ceil(c.fill_margin * needed));
  p.insert_top = c.divider() + reach + p.bodies * v / (insert_fraction * c.L() * c.W());
  const double fall = std::sqrt(2 * (p.insert_top - c.divider()) / g), drop = std::sqrt(2 * c.divider() / g);
  const double r_min = clump.min_radius() * std::max(0.1, 1 - 3 * c.size_sd);
  p.time_step = c.time_step_fraction * shape::rayleigh_time_step(r_min, clump.density, c.seed_shear_modulus, c.seed_poisson);
  p.expected_time = fall + 0.15 + (0.5 * c.L() - c.plate()) / c.panel_speed + drop + 0.4;
  return p;
}

void measure_repose(const PilingConfig& c, const std::vector<Eigen::Vector4d>& spheres, double bin, ReposeResult& r) {
  const double L = c.L(), a = c.plate(), z = c.divider(), below = z - c.panel_gap - bin;
  // The band of each fit runs from the lowest bin (the toe: the plate edge, the floor or a
  // wall) to the highest (the crest).
  const auto fit = [&](double x0, double x1, double z0, double z1) {
    const auto p = surface_profile(spheres, x0, x1, bin, z0, z1);
    double base = INFINITY;
    for (const auto& q : p) base = std::min(base, q.z);
    return fit_slope(p, std::isfinite(base) ? base : z0);
  };
  // Upper compartment: the slopes left on the fixed plates (wall to plate edge). A surface that
  // drops less than a third of the fill height over the plate did not drain: no slope there.
  const auto drained = [&](double x0, double x1, const char* side) {
    const auto p = surface_profile(spheres, x0, x1, bin, z, INFINITY);
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& q : p) lo = std::min(lo, q.z), hi = std::max(hi, q.z);
    if (!p.empty() && hi - lo >= c.fill() / 3) return fit(x0, x1, z, INFINITY);
    r.notes.push_back(fmt::format("the fill on the {} plate did not drain (its surface drops {:.1f} mm of the {:.1f} mm fill): it "
                                  "stood as a cliff at the plate edge, seeds jammed between the walls; no internal angle there",
                                  side, p.empty() ? 0.0 : (hi - lo) * 1e3, c.fill() * 1e3));
    SlopeFit none;
    none.points = -1;  // said above, not by the generic check
    return none;
  };
  r.internal.left = drained(0, a, "left");
  r.internal.right = drained(L - a, L, "right");
  // Lower compartment: both flanks of the pile on the floor.
  r.external.left = fit(0, 0.5 * L, 0, below);
  r.external.right = fit(0.5 * L, L, 0, below);
  r.upper_profile = surface_profile(spheres, 0, L, bin, z, INFINITY);
  r.lower_profile = surface_profile(spheres, 0, L, bin, 0, below);
  const auto check = [&](SlopeFit& f, const char* name) {
    if (f.points < 0) return;
    if (std::isfinite(f.r2) && f.r2 < 0.3) {  // scatter about a flat line: no slope to report
      r.notes.push_back(fmt::format("the {} surface is not a slope (R^2 = {:.2f} over {} bins); no angle there", name, f.r2, f.points));
      f.angle_deg = NAN;
      return;
    }
    if (!std::isfinite(f.angle_deg))
      r.notes.push_back(fmt::format("the {} surface has {} bins between toe and crest, too few to fit: no slope formed "
                                    "(a cliff of seeds jammed between the walls, or a box too small); raise --scale", name, f.points));
    else if (f.r2 < 0.8)
      r.notes.push_back(fmt::format("the {} slope is not straight (R^2 = {:.2f} over {} bins)", name, f.r2, f.points));
  };
  check(r.internal.left, "internal left");
  check(r.internal.right, "internal right");
  check(r.external.left, "external left");
  check(r.external.right, "external right");
  // A pile capped by the plates, or spread to the walls, is not a free slope.
  double top = 0;
  for (const auto& p : r.lower_profile) top = std::max(top, p.z);
  if (top > below - 2 * bin) r.notes.push_back("the pile below reaches the plates: its crest is cut off (fill less or raise the box)");
}

ReposeResult run_piling(const PilingConfig& c, const shape::Clump& clump, const PilingControl& control) {
  const PilingPlan plan = plan_piling(c, clump);
  World w = build_world(c, clump);
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  const bool files = !control.dir.empty();
  if (files) std::filesystem::create_directories(control.dir);
  const auto checkpoint = control.dir / "checkpoint.bin";
  RunState state;
  RunCursor cursor;
  if (control.resume) {
    if (!files) throw Error("resuming needs an output directory");
    state = load_state(control.dir);
    read_checkpoint(checkpoint, w, cursor);
    if (state.phase == 1) open_panels(w, c, state.open_time);
  } else {
    Insertion how;
    how.lo = {0, 0, c.divider() + 1e-4};
    how.hi = {c.L(), c.W(), plan.insert_top};
    how.count = plan.bodies;
    how.size_sd = c.size_sd;
    how.seed = c.seed;
    how.max_attempts_per_body = 20000;
    const int got = insert_bodies(w, body_template(clump), how).inserted;
    if (got < plan.bodies)
      state.notes.push_back(fmt::format("only {} of {} seeds fitted the insertion region", got, plan.bodies));
  }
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
    write_checkpoint(checkpoint, w, cursor);
    save_state(control.dir, state);
  };
  const double fall = std::sqrt(2 * (plan.insert_top - c.divider()) / g);
  const double open_duration = (0.5 * c.L() - c.plate()) / c.panel_speed;
  const int check_every = std::max(1, static_cast<int>(1e-3 / w.dt));  // every simulated millisecond
  bool rested = false;
  double& quiet_since = state.quiet_since;
  for (;;) {
    if (w.time >= cursor.next_output - 0.5 * w.dt) {
      if (frames) frames->write(w);
      cursor.next_output += c.frame_every;
      save();
    }
    step(w);
    if (std::llround(w.time / w.dt) % check_every) continue;  // on the run's own step count, so a resume checks alike
    bool finite = true;
    for (const auto& b : w.bodies) finite = finite && b.x.allFinite() && b.v.allFinite();
    if (!finite || w.max_overlap_ratio > 0.2)
      throw Error(fmt::format("the piling run blew up at t = {:.4g} s ({}); lower time_step_fraction (now {:g}) or raise "
                              "the seed's shear modulus", w.time, finite ? "overlap beyond 20 % of a radius" : "a non-finite state",
                              c.time_step_fraction));
    const double v = rms_speed(w);
    if (v >= c.rest_speed) quiet_since = -1;
    else if (quiet_since < 0) quiet_since = w.time;
    const bool quiet = quiet_since >= 0 && w.time - quiet_since >= rest_window;
    if (control.progress)
      control.progress({state.phase == 0 ? "fill" : "drain", w.time, plan.expected_time, v, wall_before + elapsed()});
    if (state.phase == 0) {
      const bool settled = w.time > fall + 0.05 && quiet;
      if (!settled && w.time < 0.5 * c.max_time) continue;
      if (!settled) state.notes.push_back(fmt::format("the fill had not settled at t = {:.2f} s (rms speed {:.3g} m/s); struck off anyway", w.time, v));
      // Strike off: a body with any sphere centre above the fill height goes (as LIGGGHTS' delete_atoms).
      std::vector<char> drop(w.bodies.size(), 0);
      const double level = c.divider() + c.fill();
      const auto rows = sphere_rows(w);
      const double bin = 2 * profile_bin(clump);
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
      quiet_since = -1;
      save();
    } else {
      const bool done = w.time > state.open_time + open_duration + 0.15 && quiet;
      if (done || w.time > c.max_time) {
        rested = done;
        break;
      }
    }
  }
  if (frames) frames->write(w);
  save();
  ReposeResult r;
  r.notes = state.notes;
  if (!rested)
    r.notes.push_back(fmt::format("stopped at max_time {:g} s before the seeds came to rest (rms speed {:.3g} m/s)", c.max_time,
                                  rms_speed(w)));
  measure_repose(c, sphere_rows(w), profile_bin(clump), r);
  r.bulk_density = state.bulk_density;
  r.solid_fraction = state.bulk_density / clump.density;
  r.particles = state.particles;
  r.spheres = static_cast<int>(w.spheres.size());
  r.simulated_seconds = w.time;
  r.wall_seconds = wall_before + elapsed();
  r.time_step = w.dt;
  r.open_time = state.open_time;
  r.came_to_rest = rested;
  return r;
}

std::string repose_json(const ReposeResult& r, const PilingConfig& c) {
  const auto fit = [](const SlopeFit& f) {
    return nlohmann::json{{"angle_deg", std::isfinite(f.angle_deg) ? nlohmann::json(f.angle_deg) : nlohmann::json()},
                          {"r2", std::isfinite(f.r2) ? nlohmann::json(f.r2) : nlohmann::json()},
                          {"bins", f.points}};
  };
  const auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
  nlohmann::json j{{"internal_angle_deg", num(r.internal.mean_deg())},
                   {"external_angle_deg", num(r.external.mean_deg())},
                   {"internal", {{"left", fit(r.internal.left)}, {"right", fit(r.internal.right)}}},
                   {"external", {{"left", fit(r.external.left)}, {"right", fit(r.external.right)}}},
                   {"bulk_density", r.bulk_density},
                   {"solid_fraction", r.solid_fraction},
                   {"particles", r.particles},
                   {"spheres", r.spheres},
                   {"simulated_seconds", r.simulated_seconds},
                   {"wall_seconds", r.wall_seconds},
                   {"time_step", r.time_step},
                   {"open_time", r.open_time},
                   {"came_to_rest", r.came_to_rest},
                   {"scale", c.scale},
                   {"box_mm", {c.L() * 1e3, c.H() * 1e3, c.W() * 1e3}},
                   {"notes", r.notes}};
  return j.dump(2) + "\n";
}

std::string repose_svg(const ReposeResult& r, const PilingConfig& c) {
  const double px = 700 / c.L(), margin = 40;
  const double Hpx = c.H() * px;
  const auto X = [&](double x) { return margin + x * px; };
  const auto Z = [&](double z) { return margin + Hpx - z * px; };
  std::string s = fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" "
                              "font-family=\"sans-serif\" font-size=\"13\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
                              2 * margin + 700, 2 * margin + Hpx + 30);
  s += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"none\" stroke=\"#333\"/>\n", X(0),
                   Z(c.H()), 700.0, Hpx);
  const double z = c.divider(), a = c.plate();
  for (auto [x0, x1] : {std::pair{0.0, a}, std::pair{c.L() - a, c.L()}})
    s += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#555\" stroke-width=\"3\"/>\n", X(x0),
                     Z(z), X(x1), Z(z));
  // The surfaces, broken where a bin is empty (the opening).
  const double gap = 1.5 * (r.upper_profile.size() > 1 ? r.upper_profile[1].x - r.upper_profile[0].x : 1.0);
  for (const auto* prof : {&r.upper_profile, &r.lower_profile}) {
    std::string pts;
    for (std::size_t k = 0; k < prof->size(); ++k) {
      if (k > 0 && (*prof)[k].x - (*prof)[k - 1].x > gap) {
        s += "<polyline points=\"" + pts + "\" fill=\"none\" stroke=\"#c8a040\" stroke-width=\"2\"/>\n";
        pts.clear();
      }
      pts += fmt::format("{:.1f},{:.1f} ", X((*prof)[k].x), Z((*prof)[k].z));
    }
    s += "<polyline points=\"" + pts + "\" fill=\"none\" stroke=\"#c8a040\" stroke-width=\"2\"/>\n";
  }
  const auto line = [&](const SlopeFit& f, const char* colour) {
    if (!std::isfinite(f.angle_deg) || f.used.empty()) return;
    const double x0 = f.used.front().x, x1 = f.used.back().x;
    s += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"2\"/>\n", X(x0),
                     Z(f.intercept + f.slope * x0), X(x1), Z(f.intercept + f.slope * x1), colour);
    s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" fill=\"{}\">{:.1f}°</text>\n", X(0.5 * (x0 + x1)),
                     Z(f.intercept + f.slope * 0.5 * (x0 + x1)) - 8, colour, f.angle_deg);
  };
  line(r.internal.left, "#1060c0");
  line(r.internal.right, "#1060c0");
  line(r.external.left, "#c02020");
  line(r.external.right, "#c02020");
  s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\">internal {:.1f}° (blue), external {:.1f}° (red); {} seeds, box {:.0f} x {:.0f} x "
                   "{:.0f} mm (scale {:g})</text>\n",
                   margin, 2 * margin + Hpx + 10, r.internal.mean_deg(), r.external.mean_deg(), r.particles, c.L() * 1e3,
                   c.H() * 1e3, c.W() * 1e3, c.scale);
  return s + "</svg>\n";
}

}  // namespace clumpkit::dem
