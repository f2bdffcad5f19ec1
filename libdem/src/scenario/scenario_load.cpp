// A scenario from its TOML file, table by table: materials, interactions, the simulation's
// settings, walls, bodies, counters, the time step and the output (docs/scenarios.md).
#include "clumpkit/dem/scenario/scenario.hpp"

#include "clumpkit/dem/engine/time_step.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump_file.hpp"
#include "clumpkit/shape/mesh_io.hpp"
#include "engine/toml_reader.hpp"
#include "scenario/scenario_speed.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <map>
#include <numbers>

namespace clumpkit::dem {
namespace {

// The scenario's file, its reader and its materials by name, shared by the tables' readers.
struct ScenarioFile {
  std::filesystem::path path;
  Reader r;
  std::map<std::string, int> material;

  int material_of(const std::string& where, const std::string& name) const {
    const auto it = material.find(name);
    if (it == material.end()) r.fail(where, "unknown material '" + name + "'");
    return it->second;
  }
  // A file named in the scenario, relative to the scenario's own folder.
  std::filesystem::path beside(const std::filesystem::path& file) const {
    return file.is_relative() ? path.parent_path() / file : file;
  }
};

// The simulation settings that choose the time step (read with [simulation], used at the end).
struct StepSettings {
  double fraction = 0.2, dt = 0, impact_speed = 1.0;
  bool force = false;
};

void read_materials(ScenarioFile& f, const toml::table& root, World& w) {
  const Reader& r = f.r;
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
      if (f.material.count(name)) r.fail(at + "name", "'" + name + "' is defined twice");
      f.material[name] = static_cast<int>(w.materials.size());
      w.materials.push_back({{E, nu}, rho});
    }
  if (w.materials.empty()) r.fail("material", "at least one [[material]] is required");
}

void read_interactions(const ScenarioFile& f, const toml::table& root, World& w) {
  const Reader& r = f.r;
  w.interactions.assign(w.materials.size() * w.materials.size(), Interaction{});
  if (const auto* its = r.tables(root, "interaction"))
    for (std::size_t i = 0; i < its->size(); ++i) {
      const auto& t = *(*its)[i].as_table();
      const std::string at = fmt::format("interaction[{}].", i);
      r.only(t, at, {"materials", "restitution", "friction", "rolling_friction", "rolling_damping"});
      const auto* m = t.get("materials") ? t.get("materials")->as_array() : nullptr;
      if (!m || m->size() != 2 || !(*m)[0].is_string() || !(*m)[1].is_string())
        r.fail(at + "materials", "must be a list of two material names");
      const int a = f.material_of(at + "materials", *(*m)[0].value<std::string>());
      const int b = f.material_of(at + "materials", *(*m)[1].value<std::string>());
      set_interaction(w, a, b, r.interaction(t, at, Interaction{}));
    }
}

StepSettings read_simulation(const Reader& r, const toml::table& root, Scenario& s) {
  StepSettings step;
  World& w = s.world;
  const auto* sim = r.table(root, "", "simulation");
  if (!sim) r.fail("simulation", "a [simulation] table with at least duration is required");
  r.only(*sim, "simulation.", {"duration", "time_step", "time_step_fraction", "force_time_step", "gravity",
                               "rolling_model", "impact_speed", "max_overlap"});
  s.duration = r.number(*sim, "simulation.", "duration", std::nullopt, 0.0, 1e6);
  step.fraction = r.number(*sim, "simulation.", "time_step_fraction", 0.2, 1e-4, 1.0);
  step.dt = r.number(*sim, "simulation.", "time_step", 0.0, 0.0, 1.0);
  step.impact_speed = r.number(*sim, "simulation.", "impact_speed", 1.0, speed_bound);
  s.max_overlap = r.number(*sim, "simulation.", "max_overlap", 0.15, 1e-4, 0.5);
  w.gravity = r.vec3(*sim, "simulation.", "gravity", Eigen::Vector3d(0, 0, -9.81), gravity_bound);
  const auto* f = sim->get("force_time_step");
  if (f && !f->is_boolean()) r.fail("simulation.force_time_step", "must be true or false");
  step.force = f && *f->value<bool>();
  w.rolling = r.rolling_model(*sim, "simulation.", RollingModel::none);
  return step;
}

// A motion profile: a list of rows of `width` finite numbers, [t, ...] with t strictly ascending.
std::vector<std::vector<double>> read_profile(const Reader& r, const toml::table& m, const std::string& mt, const char* key,
                                              std::size_t width) {
  std::vector<std::vector<double>> out;
  const auto* node = m.get(key);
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
}

WallMotion read_motion(const Reader& r, const toml::table& t, const std::string& at) {
  WallMotion motion;
  const auto* m = r.table(t, at, "motion");
  if (!m) return motion;
  const std::string mt = at + "motion.";
  r.only(*m, mt, {"velocity", "axis_point", "axis", "angular_velocity", "start", "end", "velocity_profile", "angle_profile"});
  motion.velocity = r.vec3(*m, mt, "velocity", Eigen::Vector3d::Zero(), speed_bound);
  motion.axis_point = r.vec3(*m, mt, "axis_point", Eigen::Vector3d::Zero());
  motion.axis = r.vec3(*m, mt, "axis", Eigen::Vector3d::UnitZ());
  if (motion.axis.norm() == 0) r.fail(mt + "axis", "must not be zero");
  motion.angular_velocity = r.number(*m, mt, "angular_velocity", 0.0, -1e4, 1e4);
  motion.start = r.number(*m, mt, "start", 0.0, 0.0, 1e6);
  motion.end = r.number(*m, mt, "end", 1e300, motion.start, 1e300);
  for (const auto& v : read_profile(r, *m, mt, "velocity_profile", 4)) motion.velocity_profile.push_back({v[0], {v[1], v[2], v[3]}});
  for (const auto& v : read_profile(r, *m, mt, "angle_profile", 2)) motion.angle_profile.push_back({v[0], v[1]});
  return motion;
}

void read_wall(const ScenarioFile& f, const toml::table& t, const std::string& at, World& w) {
  const Reader& r = f.r;
  const std::string type = r.text(t, at, "type", std::nullopt);
  if (type == "plane") {
    r.only(t, at, {"type", "point", "normal", "material"});
    const Eigen::Vector3d n = r.vec3(t, at, "normal", std::nullopt);
    if (n.norm() == 0) r.fail(at + "normal", "must not be zero");
    w.planes.push_back({r.vec3(t, at, "point", Eigen::Vector3d::Zero()), n.normalized(),
                        f.material_of(at + "material", r.text(t, at, "material", std::nullopt))});
  } else if (type == "box") {
    r.only(t, at, {"type", "lo", "hi", "open_top", "material"});
    const Eigen::Vector3d lo = r.vec3(t, at, "lo", std::nullopt), hi = r.vec3(t, at, "hi", std::nullopt);
    if ((hi - lo).minCoeff() <= 0) r.fail(at + "hi", "must exceed lo in every coordinate");
    const int m = f.material_of(at + "material", r.text(t, at, "material", std::nullopt));
    const auto* ot = t.get("open_top");
    const bool open_top = ot && ot->value<bool>().value_or(false);
    for (int k = 0; k < 3; ++k) {
      w.planes.push_back({lo, Eigen::Vector3d::Unit(k), m});
      if (k < 2 || !open_top) w.planes.push_back({hi, -Eigen::Vector3d::Unit(k), m});
    }
  } else if (type == "mesh") {
    r.only(t, at, {"type", "file", "units", "material", "motion"});
    const auto file = f.beside(r.text(t, at, "file", std::nullopt));
    const shape::Mesh mesh = shape::load_mesh(file, shape::parse_length_unit(r.text(t, at, "units", std::string("mm"))));
    const WallMotion motion = read_motion(r, t, at);
    w.meshes.push_back(make_mesh_wall(mesh.vertices, mesh.faces,
                                      f.material_of(at + "material", r.text(t, at, "material", std::nullopt)), motion));
  } else {
    r.fail(at + "type", "'" + type + "' is not one of plane, box, mesh");
  }
}

void read_walls(const ScenarioFile& f, const toml::table& root, World& w) {
  if (const auto* walls = f.r.tables(root, "wall"))
    for (std::size_t i = 0; i < walls->size(); ++i) read_wall(f, *(*walls)[i].as_table(), fmt::format("wall[{}].", i), w);
}

// The body of a [[bodies]] group: a clump file's, or one sphere's.
BodyTemplate read_body(const ScenarioFile& f, const toml::table& t, const std::string& at, int material, Scenario& s) {
  const Reader& r = f.r;
  BodyTemplate tpl;
  if (t.contains("clump") == t.contains("sphere_radius")) r.fail(at + "clump", "give exactly one of clump, sphere_radius");
  if (t.contains("clump")) {
    const auto file = f.beside(r.text(t, at, "clump", std::nullopt));
    const shape::ClumpDocument doc = shape::read_clump_file(file);
    s.identity += " clump " + shape::file_hash(file);
    return body_template(doc.clump);
  }
  const double rad = r.number(t, at, "sphere_radius", std::nullopt, 1e-7, 10.0);
  const double rho = r.number(t, at, "density", s.world.materials[material].density, density_bound);
  tpl.spheres.push_back({Eigen::Vector3d::Zero(), rad});
  tpl.mass = rho * 4.0 / 3.0 * std::numbers::pi * rad * rad * rad;  // m = rho 4/3 pi r^3
  tpl.inertia = Eigen::Vector3d::Constant(0.4 * tpl.mass * rad * rad);  // I = 2/5 m r^2
  return tpl;
}

Insertion read_insertion(const Reader& r, const toml::table& t, const std::string& at, int material) {
  Insertion ins;
  ins.lo = r.vec3(t, at, "lo", std::nullopt);
  ins.hi = r.vec3(t, at, "hi", std::nullopt);
  ins.count = static_cast<int>(r.whole(t, at, "count", 1.0, 1.0, 1e7));
  ins.size_sd = r.number(t, at, "size_sd", 0.0, 0.0, 0.3);
  ins.seed = static_cast<std::uint64_t>(r.whole(t, at, "seed", 1.0, 0.0, 1e15));
  ins.velocity = r.vec3(t, at, "velocity", Eigen::Vector3d::Zero(), speed_bound);
  const auto* ro = t.get("random_orientation");
  ins.random_orientation = !ro || ro->value<bool>().value_or(true);
  ins.material = material;
  return ins;
}

void read_bodies(const ScenarioFile& f, const toml::table& root, Scenario& s) {
  const Reader& r = f.r;
  const auto* groups = r.tables(root, "bodies");
  constexpr double max_scenario_spheres = 5e6;
  double planned_spheres = 0;
  if (!groups) r.fail("bodies", "at least one [[bodies]] group is required");
  for (std::size_t i = 0; i < groups->size(); ++i) {
    const auto& t = *(*groups)[i].as_table();
    const std::string at = fmt::format("bodies[{}].", i);
    r.only(t, at, {"clump", "sphere_radius", "density", "count", "lo", "hi", "material", "size_sd", "seed", "velocity",
                   "random_orientation", "batches", "every"});
    const int m = f.material_of(at + "material", r.text(t, at, "material", std::nullopt));
    const BodyTemplate tpl = read_body(f, t, at, m, s);
    const Insertion ins = read_insertion(r, t, at, m);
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
    const InsertionResult res = insert_bodies(s.world, tpl, ins);
    if (res.inserted < ins.count)
      s.notes.push_back(fmt::format("bodies[{}]: only {} of {} bodies fit in the region", i, res.inserted, ins.count));
    s.groups.push_back(g);
  }
}

// A counter: a plane or a box that counts the bodies crossing into it.
Counter read_counter(const Reader& r, const toml::table& t, std::size_t i, const std::vector<Counter>& earlier) {
  const std::string at = fmt::format("counter[{}].", i);
  Counter c;
  c.name = r.text(t, at, "name", fmt::format("counter{}", i));
  if (c.name.empty() || c.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") != std::string::npos)
    r.fail(at + "name", "use letters, digits, '_' and '-' only (it names a series.csv column)");
  for (const auto& other : earlier)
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
  return c;
}

void read_counters(const Reader& r, const toml::table& root, Scenario& s) {
  if (const auto* counters = r.tables(root, "counter"))
    for (std::size_t i = 0; i < counters->size(); ++i) s.counters.push_back(read_counter(r, *(*counters)[i].as_table(), i, s.counters));
}

// Time step: explicit, or a fraction of the Rayleigh step; checked either way. Then the speed
// the scene itself reaches, said when the time step was not chosen for it.
void choose_time_step(const std::filesystem::path& path, const StepSettings& step, Scenario& s) {
  World& w = s.world;
  const TimeStepEstimate e = estimate_time_step(w, step.impact_speed);
  w.dt = step.dt > 0 ? step.dt : step.fraction * e.rayleigh;
  try {
    check_time_step(w, w.dt, 0.4, step.impact_speed, step.force);
  } catch (const Error& err) {
    throw Error(fmt::format("{}: simulation.time_step: {}", path.string(), err.what()));
  }
  const SpeedScale speed = scenario_speed(w, s.groups);
  s.expected_speed = speed.speed, s.expected_speed_source = speed.source;
  if (const std::string cause = speed_cause(w, speed, s.max_overlap); !cause.empty())
    s.notes.push_back(cause + " (a run may blow up)");
}

void read_output(const Reader& r, const toml::table& root, Scenario& s) {
  const auto* out = r.table(root, "", "output");
  if (!out) return;
  r.only(*out, "output.", {"every", "frames"});
  s.output.every = r.number(*out, "output.", "every", 0.01, 1e-9, 1e6);
  const auto* f = out->get("frames");
  s.output.frames = !f || f->value<bool>().value_or(true);
}

}  // namespace

Scenario load_scenario(const std::filesystem::path& path) {
  ScenarioFile f{path, Reader{path.string()}, {}};
  const toml::table root = parse_toml(path.string());
  f.r.only(root, "", {"simulation", "material", "interaction", "wall", "bodies", "counter", "output"});
  Scenario s;
  s.identity = "scenario " + shape::file_hash(path);
  read_materials(f, root, s.world);
  read_interactions(f, root, s.world);
  const StepSettings step = read_simulation(f.r, root, s);
  read_walls(f, root, s.world);
  read_bodies(f, root, s);
  read_counters(f.r, root, s);
  choose_time_step(path, step, s);
  read_output(f.r, root, s);
  return s;
}

}  // namespace clumpkit::dem
