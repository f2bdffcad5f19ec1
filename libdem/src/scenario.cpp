#include "clumpkit/dem/scenario.hpp"

#include "clumpkit/atomic_file.hpp"
#include "clumpkit/dem/checkpoint.hpp"
#include "clumpkit/dem/insertion.hpp"
#include "clumpkit/dem/output.hpp"
#include "clumpkit/dem/step.hpp"
#include "clumpkit/dem/time_step.hpp"
#include "clumpkit/dem/world_measures.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump_file.hpp"
#include "clumpkit/shape/mesh_io.hpp"
#include "scenario_speed.hpp"
#include "toml_reader.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

namespace clumpkit::dem {

Scenario load_scenario(const std::filesystem::path& path) {
  Reader r{path.string()};
  const toml::table root = parse_toml(path.string());
  r.only(root, "", {"simulation", "material", "interaction", "wall", "bodies", "counter", "output"});
  Scenario s;
  s.identity = "scenario " + shape::file_hash(path);
  World& w = s.world;

  // Materials by name.
  std::map<std::string, int> material;
  if (const auto* mats = r.tables(root, "material"))
    for (std::size_t i = 0; i < mats->size(); ++i) {
      const auto& t = *(*mats)[i].as_table();
      const std::string at = fmt::format("material[{}].", i);
      r.only(t, at, {"name", "youngs_modulus", "shear_modulus", "poisson_ratio", "density"});
      const std::string name = r.text(t, at, "name", std::nullopt);
      const double nu = r.number(t, at, "poisson_ratio", 0.3, poisson_ratio_bound);
      double E = 0;
      if (t.contains("youngs_modulus") && t.contains("shear_modulus"))
        r.fail(at + "shear_modulus", "give youngs_modulus or shear_modulus, not both");
      if (t.contains("shear_modulus")) E = youngs_modulus(r.number(t, at, "shear_modulus", std::nullopt, shear_modulus_bound), nu);
      else E = r.number(t, at, "youngs_modulus", std::nullopt, youngs_modulus_bound);
      const double rho = r.number(t, at, "density", std::nullopt, density_bound);
      if (material.count(name)) r.fail(at + "name", "'" + name + "' is defined twice");
      material[name] = static_cast<int>(w.materials.size());
      w.materials.push_back({{E, nu}, rho});
    }
  if (w.materials.empty()) r.fail("material", "at least one [[material]] is required");
  w.interactions.assign(w.materials.size() * w.materials.size(), Interaction{});
  const auto material_of = [&](const std::string& where, const std::string& name) {
    const auto it = material.find(name);
    if (it == material.end()) r.fail(where, "unknown material '" + name + "'");
    return it->second;
  };
  if (const auto* its = r.tables(root, "interaction"))
    for (std::size_t i = 0; i < its->size(); ++i) {
      const auto& t = *(*its)[i].as_table();
      const std::string at = fmt::format("interaction[{}].", i);
      r.only(t, at, {"materials", "restitution", "friction", "rolling_friction", "rolling_damping"});
      const auto* m = t.get("materials") ? t.get("materials")->as_array() : nullptr;
      if (!m || m->size() != 2 || !(*m)[0].is_string() || !(*m)[1].is_string())
        r.fail(at + "materials", "must be a list of two material names");
      const int a = material_of(at + "materials", *(*m)[0].value<std::string>());
      const int b = material_of(at + "materials", *(*m)[1].value<std::string>());
      set_interaction(w, a, b, r.interaction(t, at, Interaction{}));
    }

  // Simulation settings.
  double fraction = 0.2, dt = 0, impact_speed = 1.0;
  bool force = false;
  if (const auto* sim = r.table(root, "", "simulation")) {
    r.only(*sim, "simulation.", {"duration", "time_step", "time_step_fraction", "force_time_step", "gravity",
                                 "rolling_model", "impact_speed", "max_overlap"});
    s.duration = r.number(*sim, "simulation.", "duration", std::nullopt, 0.0, 1e6);
    fraction = r.number(*sim, "simulation.", "time_step_fraction", 0.2, 1e-4, 1.0);
    dt = r.number(*sim, "simulation.", "time_step", 0.0, 0.0, 1.0);
    impact_speed = r.number(*sim, "simulation.", "impact_speed", 1.0, speed_bound);
    s.max_overlap = r.number(*sim, "simulation.", "max_overlap", 0.15, 1e-4, 0.5);
    w.gravity = r.vec3(*sim, "simulation.", "gravity", Eigen::Vector3d(0, 0, -9.81), gravity_bound);
    const auto* f = sim->get("force_time_step");
    if (f && !f->is_boolean()) r.fail("simulation.force_time_step", "must be true or false");
    force = f && *f->value<bool>();
    w.rolling = r.rolling_model(*sim, "simulation.", RollingModel::none);
  } else {
    r.fail("simulation", "a [simulation] table with at least duration is required");
  }

  // Walls.
  if (const auto* walls = r.tables(root, "wall"))
    for (std::size_t i = 0; i < walls->size(); ++i) {
      const auto& t = *(*walls)[i].as_table();
      const std::string at = fmt::format("wall[{}].", i);
      const std::string type = r.text(t, at, "type", std::nullopt);
      if (type == "plane") {
        r.only(t, at, {"type", "point", "normal", "material"});
        const Eigen::Vector3d n = r.vec3(t, at, "normal", std::nullopt);
        if (n.norm() == 0) r.fail(at + "normal", "must not be zero");
        w.planes.push_back({r.vec3(t, at, "point", Eigen::Vector3d::Zero()), n.normalized(),
                            material_of(at + "material", r.text(t, at, "material", std::nullopt))});
      } else if (type == "box") {
        r.only(t, at, {"type", "lo", "hi", "open_top", "material"});
        const Eigen::Vector3d lo = r.vec3(t, at, "lo", std::nullopt), hi = r.vec3(t, at, "hi", std::nullopt);
        if ((hi - lo).minCoeff() <= 0) r.fail(at + "hi", "must exceed lo in every coordinate");
        const int m = material_of(at + "material", r.text(t, at, "material", std::nullopt));
        const auto* ot = t.get("open_top");
        const bool open_top = ot && ot->value<bool>().value_or(false);
        for (int k = 0; k < 3; ++k) {
          w.planes.push_back({lo, Eigen::Vector3d::Unit(k), m});
          if (k < 2 || !open_top) w.planes.push_back({hi, -Eigen::Vector3d::Unit(k), m});
        }
      } else if (type == "mesh") {
        r.only(t, at, {"type", "file", "units", "material", "motion"});
        auto file = std::filesystem::path(r.text(t, at, "file", std::nullopt));
        if (file.is_relative()) file = path.parent_path() / file;
        const shape::Mesh mesh =
            shape::load_mesh(file, shape::parse_length_unit(r.text(t, at, "units", std::string("mm"))));
        WallMotion motion;
        if (const auto* m = r.table(t, at, "motion")) {
          const std::string mt = at + "motion.";
          r.only(*m, mt, {"velocity", "axis_point", "axis", "angular_velocity", "start", "end", "velocity_profile",
                          "angle_profile"});
          motion.velocity = r.vec3(*m, mt, "velocity", Eigen::Vector3d::Zero(), speed_bound);
          motion.axis_point = r.vec3(*m, mt, "axis_point", Eigen::Vector3d::Zero());
          motion.axis = r.vec3(*m, mt, "axis", Eigen::Vector3d::UnitZ());
          if (motion.axis.norm() == 0) r.fail(mt + "axis", "must not be zero");
          motion.angular_velocity = r.number(*m, mt, "angular_velocity", 0.0, -1e4, 1e4);
          motion.start = r.number(*m, mt, "start", 0.0, 0.0, 1e6);
          motion.end = r.number(*m, mt, "end", 1e300, motion.start, 1e300);
          // Profiles: lists of [t, vx, vy, vz] and [t, theta_rad], t strictly ascending.
          const auto rows = [&](const char* key, std::size_t width) {
            std::vector<std::vector<double>> out;
            const auto* node = m->get(key);
            if (!node) return out;
            const auto* a = node->as_array();
            if (!a || a->size() < 2) r.fail(mt + key, "must be a list of at least two rows");
            for (const auto& row : *a) {
              const auto* ra = row.as_array();
              if (!ra || ra->size() != width) r.fail(mt + key, fmt::format("every row must hold {} numbers", width));
              std::vector<double> v;
              for (const auto& x : *ra) {
                const auto d = x.value<double>();
                if (!d || !std::isfinite(*d)) r.fail(mt + key, "rows must hold finite numbers");
                v.push_back(*d);
              }
              if (!out.empty() && !(v[0] > out.back()[0])) r.fail(mt + key, "times must be strictly ascending");
              if (width == 4) r.check_length(Eigen::Vector3d(v[1], v[2], v[3]), mt + key, speed_bound);
              out.push_back(v);
            }
            return out;
          };
          for (const auto& v : rows("velocity_profile", 4)) motion.velocity_profile.push_back({v[0], {v[1], v[2], v[3]}});
          for (const auto& v : rows("angle_profile", 2)) motion.angle_profile.push_back({v[0], v[1]});
        }
        w.meshes.push_back(make_mesh_wall(mesh.vertices, mesh.faces,
                                          material_of(at + "material", r.text(t, at, "material", std::nullopt)),
                                          motion));
      } else {
        r.fail(at + "type", "'" + type + "' is not one of plane, box, mesh");
      }
    }

  // Bodies.
  const auto* groups = r.tables(root, "bodies");
  constexpr double max_scenario_spheres = 5e6;
  double planned_spheres = 0;
  if (!groups) r.fail("bodies", "at least one [[bodies]] group is required");
  for (std::size_t i = 0; i < groups->size(); ++i) {
    const auto& t = *(*groups)[i].as_table();
    const std::string at = fmt::format("bodies[{}].", i);
    r.only(t, at, {"clump", "sphere_radius", "density", "count", "lo", "hi", "material", "size_sd", "seed", "velocity",
                   "random_orientation", "batches", "every"});
    const int m = material_of(at + "material", r.text(t, at, "material", std::nullopt));
    BodyTemplate tpl;
    if (t.contains("clump") == t.contains("sphere_radius")) r.fail(at + "clump", "give exactly one of clump, sphere_radius");
    if (t.contains("clump")) {
      auto file = std::filesystem::path(r.text(t, at, "clump", std::nullopt));
      if (file.is_relative()) file = path.parent_path() / file;
      const shape::ClumpDocument doc = shape::read_clump_file(file);
      s.identity += " clump " + shape::file_hash(file);
      tpl = body_template(doc.clump);
    } else {
      const double rad = r.number(t, at, "sphere_radius", std::nullopt, 1e-7, 10.0);
      const double rho = r.number(t, at, "density", w.materials[m].density, density_bound);
      tpl.spheres.push_back({Eigen::Vector3d::Zero(), rad});
      tpl.mass = rho * 4.0 / 3.0 * std::numbers::pi * rad * rad * rad;
      tpl.inertia = Eigen::Vector3d::Constant(0.4 * tpl.mass * rad * rad);
    }
    Insertion ins;
    ins.lo = r.vec3(t, at, "lo", std::nullopt);
    ins.hi = r.vec3(t, at, "hi", std::nullopt);
    ins.count = static_cast<int>(r.whole(t, at, "count", 1.0, 1.0, 1e7));
    ins.size_sd = r.number(t, at, "size_sd", 0.0, 0.0, 0.3);
    ins.seed = static_cast<std::uint64_t>(r.whole(t, at, "seed", 1.0, 0.0, 1e15));
    ins.velocity = r.vec3(t, at, "velocity", Eigen::Vector3d::Zero(), speed_bound);
    const auto* ro = t.get("random_orientation");
    ins.random_orientation = !ro || ro->value<bool>().value_or(true);
    ins.material = m;
    InsertionGroup g{tpl, ins, static_cast<int>(r.whole(t, at, "batches", 1.0, 1.0, 1e6)), 0.0};
    g.every = r.number(t, at, "every", 0.0, 0.0, 1e6);
    if (g.batches > 1 && !(g.every > 0)) r.fail(at + "every", "more than one batch needs every > 0 (s between batches)");
    // Refused before any placing: more spheres than the in-memory engine is built for.
    planned_spheres += static_cast<double>(ins.count) * g.batches * static_cast<double>(tpl.spheres.size());
    if (planned_spheres > max_scenario_spheres)
      r.fail(at + "count", fmt::format("{} bodies x {} batch{} of {} sphere{} bring the scenario to {:.3g} spheres, more than the "
                                       "{:.0e} clumpkit's engine holds; lower count or batches (a run of millions of "
                                       "spheres belongs to an MPI code such as LIGGGHTS)",
                                       ins.count, g.batches, g.batches == 1 ? "" : "es", tpl.spheres.size(),
                                       tpl.spheres.size() == 1 ? "" : "s", planned_spheres, max_scenario_spheres));
    const InsertionResult res = insert_bodies(w, tpl, ins);
    if (res.inserted < ins.count)
      s.notes.push_back(fmt::format("bodies[{}]: only {} of {} bodies fit in the region", i, res.inserted, ins.count));
    s.groups.push_back(g);
  }

  // Counters: planes or boxes that count the bodies crossing into them.
  if (const auto* counters = r.tables(root, "counter"))
    for (std::size_t i = 0; i < counters->size(); ++i) {
      const auto& t = *(*counters)[i].as_table();
      const std::string at = fmt::format("counter[{}].", i);
      Counter c;
      c.name = r.text(t, at, "name", fmt::format("counter{}", i));
      if (c.name.empty() || c.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") != std::string::npos)
        r.fail(at + "name", "use letters, digits, '_' and '-' only (it names a series.csv column)");
      for (const auto& other : s.counters)
        if (other.name == c.name) r.fail(at + "name", "'" + c.name + "' is used twice");
      const std::string type = r.text(t, at, "type", std::string("plane"));
      if (type == "plane") {
        r.only(t, at, {"name", "type", "point", "normal"});
        c.point = r.vec3(t, at, "point", std::nullopt);
        c.normal = r.vec3(t, at, "normal", Eigen::Vector3d::UnitZ());
        if (c.normal.norm() == 0) r.fail(at + "normal", "must not be zero (it points to the side bodies come from)");
        c.normal.normalize();
      } else if (type == "box") {
        r.only(t, at, {"name", "type", "lo", "hi"});
        c.box = true;
        c.lo = r.vec3(t, at, "lo", std::nullopt), c.hi = r.vec3(t, at, "hi", std::nullopt);
        if ((c.hi - c.lo).minCoeff() <= 0) r.fail(at + "hi", "must exceed lo in every coordinate");
      } else {
        r.fail(at + "type", "'" + type + "' is not one of plane, box");
      }
      s.counters.push_back(c);
    }

  // Time step: explicit, or a fraction of the Rayleigh step; checked either way.
  const TimeStepEstimate e = estimate_time_step(w, impact_speed);
  w.dt = dt > 0 ? dt : fraction * e.rayleigh;
  try {
    check_time_step(w, w.dt, 0.4, impact_speed, force);
  } catch (const Error& err) {
    throw Error(fmt::format("{}: simulation.time_step: {}", path.string(), err.what()));
  }

  // The speed the scene itself reaches, said when the time step was not chosen for it.
  const SpeedScale speed = scenario_speed(w, s.groups);
  s.expected_speed = speed.speed, s.expected_speed_source = speed.source;
  if (const std::string cause = speed_cause(w, speed, s.max_overlap); !cause.empty())
    s.notes.push_back(cause + " (a run may blow up)");

  if (const auto* out = r.table(root, "", "output")) {
    r.only(*out, "output.", {"every", "frames"});
    s.output.every = r.number(*out, "output.", "every", 0.01, 1e-9, 1e6);
    const auto* f = out->get("frames");
    s.output.frames = !f || f->value<bool>().value_or(true);
  }
  return s;
}

namespace {

// The time series of an interrupted run, up to the checkpoint's time: rows written after it (a
// kill between the series and checkpoint renames) are dropped, as the resumed run writes them
// again. A missing series, or one with another header, cannot be continued.
std::string resumed_series(const std::filesystem::path& path, const std::string& header, double until) {
  std::ifstream in(path);
  if (!in)
    throw Error(fmt::format("cannot resume: '{}' is missing, so the run's time series cannot be continued; rerun from "
                            "the start", path.string()));
  std::string line, out;
  if (!std::getline(in, line) || line + "\n" != header)
    throw Error(fmt::format("cannot resume: '{}' does not start with this scenario's header; rerun from the start",
                            path.string()));
  out = header;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    double t = 0;
    try {
      t = std::stod(line);
    } catch (const std::exception&) {
      throw Error(fmt::format("cannot resume: '{}' has a row that does not start with a time; rerun from the start",
                              path.string()));
    }
    if (t > until) break;
    out += line + "\n";
  }
  return out;
}

// series.csv: the world's columns, then one count_NAME per counter.
std::string series_header(const World& w, const std::vector<Counter>& counters) {
  std::string h = time_series_header(w);
  if (counters.empty()) return h;
  h.pop_back();
  return h + counter_header(counters) + "\n";
}

std::string series_row(const World& w, const std::vector<Counter>& counters, const CounterState& state) {
  std::string row = time_series_row(w);
  if (counters.empty()) return row;
  row.pop_back();
  return row + counter_row(state, counters.size()) + "\n";
}

// Refused before any work: a body that starts behind a plane wall, or into it by more than the
// overlap a run allows, would be thrown out by the first contact force (the blow-up message
// would then blame the time step).
void check_bodies_clear_of_planes(const World& w, double max_overlap) {
  for (std::size_t k = 0; k < w.spheres.size(); ++k) {
    const Sphere& sp = w.spheres[k];
    const Body& b = w.bodies[static_cast<std::size_t>(sp.body)];
    const Eigen::Vector3d c = b.x + b.q * sp.offset;
    for (std::size_t p = 0; p < w.planes.size(); ++p) {
      const Plane& pl = w.planes[p];
      const double d = pl.normal.normalized().dot(c - pl.point);  // signed distance, + on the bodies' side
      if (sp.radius - d > max_overlap * sp.radius)
        throw Error(fmt::format(
            "body {} starts {} plane wall {} (point ({:g}, {:g}, {:g}) m, normal ({:g}, {:g}, {:g})): its sphere's centre is "
            "{:.3g} m {} the plane, radius {:.3g} m; bodies live on the side the normal points to: move the body or the "
            "wall, or turn the normal",
            sp.body, d < 0 ? "behind" : "into", p, pl.point.x(), pl.point.y(), pl.point.z(), pl.normal.x(),
            pl.normal.y(), pl.normal.z(), std::abs(d), d < 0 ? "behind" : "in front of", sp.radius));
    }
  }
}

}  // namespace

RunSummary run_scenario(Scenario& s, const std::filesystem::path& dir,
                        const std::function<void(const RunProgress&)>& progress, const RunControl& control) {
  World& w = s.world;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!std::filesystem::is_directory(dir)) throw Error("cannot create the output directory " + dir.string());
  const auto t0 = std::chrono::steady_clock::now();
  const auto checkpoint = dir / "checkpoint.bin";
  RunCursor cursor;
  cursor.batches_done.assign(s.groups.size(), 1);  // the first batch of every group is placed by load_scenario
  std::string series;
  if (control.resume) {
    read_checkpoint(checkpoint, w, cursor, s.identity, s.duration);
    series = resumed_series(dir / "series.csv", series_header(w, s.counters), w.time + 0.5 * w.dt);
  } else {
    series = series_header(w, s.counters);
  }
  FrameSeries frames(dir, "frame", cursor.frame_times);
  RunSummary sum;
  const double end = control.until >= 0 ? std::min(control.until, s.duration) : s.duration;
  if (!control.resume) check_bodies_clear_of_planes(w, s.max_overlap);
  // Refused before any work: a run no machine finishes (a huge duration, or a tiny time step).
  constexpr double max_steps = 1e10;
  const double steps = (end - w.time) / w.dt;
  if (!(steps <= max_steps))
    throw Error(fmt::format("the run would take {:.3g} steps (simulation.duration {:g} s at dt {:.3g} s), more than {:.0e}; "
                            "shorten the duration or use larger bodies",
                            steps, end - w.time, w.dt, max_steps));
  if (!w.forces_ready) compute_forces(w);
  // Mechanical energy KE + m g h can only fall without driven walls or new bodies (contacts
  // dissipate or store it); a rise beyond 50 % of the reference is a blow-up.
  const auto mechanical = [&] {
    double e = kinetic_energy(w);
    for (const auto& b : w.bodies) e -= b.mass * w.gravity.dot(b.x);
    return e;
  };
  bool driven = false;
  for (const auto& m : w.meshes)
    driven = driven || m.motion.velocity.norm() > 0 || m.motion.angular_velocity != 0 ||
             !m.motion.velocity_profile.empty() || !m.motion.angle_profile.empty();
  double e_ref = mechanical(), e_scale = std::abs(e_ref) + kinetic_energy(w) + 1e-30;
  const auto save = [&] {
    cursor.frame_times = frames.times();
    // The series first: a kill between the two renames leaves rows past the checkpoint, which a
    // resume drops, never a checkpoint past the series.
    write_file_atomically(dir / "series.csv", series);
    if (!s.counters.empty()) write_file_atomically(dir / "counts.csv", count_events_csv(s.counters, cursor.counters));
    write_checkpoint(checkpoint, w, cursor, s.identity);
  };
  if (!s.counters.empty() && !control.resume) update_counters(w, s.counters, cursor.counters);
  while (true) {
    if (w.time >= cursor.next_output - 0.5 * w.dt) {
      series += series_row(w, s.counters, cursor.counters);
      if (s.output.frames) frames.write(w);
      cursor.next_output += s.output.every;
      save();
      if (progress)
        progress({w.time, s.duration, kinetic_energy(w),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()});
    }
    if (w.time >= end - 0.5 * w.dt) break;
    for (std::size_t g = 0; g < s.groups.size(); ++g) {  // rain: the next batch when its time comes
      InsertionGroup& grp = s.groups[g];
      int& done = cursor.batches_done[g];
      if (done < grp.batches && w.time >= done * grp.every - 0.5 * w.dt) {
        Insertion how = grp.how;
        how.seed += static_cast<std::uint64_t>(done);
        insert_bodies(w, grp.body, how);
        ++done;
        e_ref = mechanical(), e_scale = std::abs(e_ref) + kinetic_energy(w) + 1e-30;
      }
    }
    step(w);
    ++sum.steps;
    if (!s.counters.empty()) update_counters(w, s.counters, cursor.counters);
    bool finite = true;
    for (const auto& b : w.bodies) finite = finite && b.x.allFinite() && b.v.allFinite() && b.L.allFinite();
    const double e_now = finite && !driven ? mechanical() : e_ref;
    const bool grew = e_now > e_ref + 0.5 * e_scale;
    if (!finite || w.max_overlap_ratio > s.max_overlap || grew) {
      write_file_atomically(dir / "series.csv", series);
      const std::string cause = speed_cause(w, {s.expected_speed, s.expected_speed_source}, s.max_overlap);
      throw Error(fmt::format("blow-up at t = {:.6g} s (step {}): {}; the series so far is in {} and the last good "
                              "state in {}; {}",
                              w.time, sum.steps,
                              !finite ? std::string("a body's state is not finite")
                              : grew  ? fmt::format("the mechanical energy grew from {:.4g} J to {:.4g} J", e_ref, e_now)
                                      : fmt::format("overlap {:.1f} % of a radius exceeds simulation.max_overlap {:.1f} %",
                                                    100 * w.max_overlap_ratio, 100 * s.max_overlap),
                              (dir / "series.csv").string(), checkpoint.string(),
                              cause.empty() ? "reduce the time step (simulation.time_step_fraction) or stiffen the materials" : cause));
    }
  }
  save();
  sum.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  sum.final_kinetic_energy = kinetic_energy(w);
  sum.frames = frames.frames();
  return sum;
}

}  // namespace clumpkit::dem
