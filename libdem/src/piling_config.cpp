#include "clumpkit/dem/piling.hpp"

#include "toml_reader.hpp"

namespace clumpkit::dem {
namespace {

Interaction interaction(const Reader& r, const toml::table& root, const std::string& name, Interaction i) {
  const auto* t = root[name].as_table();
  if (!t) return i;
  const std::string at = name + ".";
  r.only(*t, at, {"restitution", "friction", "rolling_friction", "rolling_damping"});
  i.restitution = r.number(*t, at, "restitution", i.restitution, 0.01, 1.0);
  i.friction = r.number(*t, at, "friction", i.friction, 0.0, 10.0);
  i.rolling_friction = r.number(*t, at, "rolling_friction", i.rolling_friction, 0.0, 1.0);
  i.rolling_damping = r.number(*t, at, "rolling_damping", i.rolling_damping, 0.0, 10.0);
  return i;
}

}  // namespace

PilingConfig load_piling_config(const std::filesystem::path& path) {
  const Reader r{path.string()};
  const toml::table root = parse_toml(path.string());
  r.only(root, "", {"box", "seed", "glass", "steel", "seed_seed", "seed_glass", "seed_steel", "simulation"});
  PilingConfig c;
  if (const auto* t = root["box"].as_table()) {
    r.only(*t, "box.", {"length", "height", "width", "plate_width", "panel_gap", "panel_speed", "fill_height", "scale"});
    c.length = r.number(*t, "box.", "length", c.length, 1e-3, 10.0);
    c.height = r.number(*t, "box.", "height", c.height, 1e-3, 10.0);
    c.width = r.number(*t, "box.", "width", c.width, 1e-3, 10.0);
    c.plate_width = r.number(*t, "box.", "plate_width", c.plate_width, 1e-4, 0.5 * c.length);
    c.panel_gap = r.number(*t, "box.", "panel_gap", c.panel_gap, 0.0, 0.1);
    c.panel_speed = r.number(*t, "box.", "panel_speed", c.panel_speed, 1e-3, 100.0);
    c.fill_height = r.number(*t, "box.", "fill_height", c.fill_height, 1e-4, 0.5 * c.height);
    c.scale = r.number(*t, "box.", "scale", c.scale, 1e-3, 100.0);
  }
  if (const auto* t = root["seed"].as_table()) {
    r.only(*t, "seed.", {"shear_modulus", "poisson_ratio", "size_sd"});
    c.seed_shear_modulus = r.number(*t, "seed.", "shear_modulus", c.seed_shear_modulus, 1e4, 1e12);
    c.seed_poisson = r.number(*t, "seed.", "poisson_ratio", c.seed_poisson, 0.0, 0.49);
    c.size_sd = r.number(*t, "seed.", "size_sd", c.size_sd, 0.0, 0.3);
  }
  for (auto [name, G, nu] : {std::tuple{"glass", &c.glass_shear_modulus, &c.glass_poisson},
                             std::tuple{"steel", &c.steel_shear_modulus, &c.steel_poisson}}) {
    const auto* t = root[name].as_table();
    if (!t) continue;
    const std::string at = std::string(name) + ".";
    r.only(*t, at, {"shear_modulus", "poisson_ratio"});
    *G = r.number(*t, at, "shear_modulus", *G, 1e4, 1e13);
    *nu = r.number(*t, at, "poisson_ratio", *nu, 0.0, 0.49);
  }
  c.seed_seed = interaction(r, root, "seed_seed", c.seed_seed);
  c.seed_glass = interaction(r, root, "seed_glass", c.seed_glass);
  c.seed_steel = interaction(r, root, "seed_steel", c.seed_steel);
  if (const auto* t = root["simulation"].as_table()) {
    r.only(*t, "simulation.", {"rolling_model", "time_step_fraction", "rest_speed", "max_time", "fill_margin", "seed",
                               "frame_every", "threads"});
    const std::string m = r.text(*t, "simulation.", "rolling_model", "cdt");
    if (m == "none") c.rolling = RollingModel::none;
    else if (m == "standard") c.rolling = RollingModel::standard;
    else if (m == "cdt") c.rolling = RollingModel::cdt;
    else if (m == "epsd") c.rolling = RollingModel::epsd;
    else r.fail("simulation.rolling_model", "'" + m + "' is not one of none, standard, cdt, epsd");
    c.time_step_fraction = r.number(*t, "simulation.", "time_step_fraction", c.time_step_fraction, 0.01, 0.4);
    c.rest_speed = r.number(*t, "simulation.", "rest_speed", c.rest_speed, 1e-6, 1.0);
    c.max_time = r.number(*t, "simulation.", "max_time", c.max_time, 0.01, 1e4);
    c.fill_margin = r.number(*t, "simulation.", "fill_margin", c.fill_margin, 1.0, 3.0);
    c.seed = static_cast<std::uint64_t>(r.number(*t, "simulation.", "seed", static_cast<double>(c.seed), 0.0, 1e15));
    c.frame_every = r.number(*t, "simulation.", "frame_every", c.frame_every, 1e-4, 100.0);
    c.threads = static_cast<int>(r.number(*t, "simulation.", "threads", 0.0, 0.0, 256.0));
  }
  if (2 * c.plate_width >= c.length) r.fail("box.plate_width", "two plates must leave an opening (2 plate_width < length)");
  return c;
}

}  // namespace clumpkit::dem
