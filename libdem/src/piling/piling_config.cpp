#include "clumpkit/dem/piling/piling.hpp"

#include "engine/clump_fingerprint.hpp"
#include "clumpkit/hash.hpp"
#include "engine/toml_reader.hpp"

#include <fmt/format.h>

#include <cmath>

namespace clumpkit::dem {
namespace {

Interaction interaction(const Reader& r, const toml::table& root, const std::string& name, const Interaction& i) {
  const auto* t = r.table(root, "", name);
  if (!t) return i;
  r.only(*t, name + ".", {"restitution", "friction", "rolling_friction", "rolling_damping"});
  return r.interaction(*t, name + ".", i);
}

}  // namespace

PilingConfig study_piling_config() {
  PilingConfig c;
  c.scale = 0.4;
  c.seed_shear_modulus = 2.5e6;
  c.time_step_fraction = 0.3;
  c.fill_margin = 1.15;
  return c;
}

PilingConfig quick_piling_config() {
  PilingConfig c = study_piling_config();
  c.scale = 0.2;
  return c;
}

std::string piling_fingerprint(const PilingConfig& c, const shape::Clump& clump) {
  // The walls' geometry (piling_walls.hpp) by its version: 2, plates with their edge faces; and
  // the converged drain end's rule by its version: 2, the means of the window's halves (1 bounded
  // the range, which a large pile's jittering external read-out never met).
  std::string t = std::string(c.drain_end == DrainEnd::converged ? "drain 2|" : "") + "walls 2|" + fmt::format("{:a} {:a} {:a} {:a} {:a} {:a} {:a} {:a}|{:a} {:a} {:a} {:a} {:a} {:a}|", c.length, c.height, c.width,
                              c.plate_width, c.panel_gap, c.panel_speed, c.fill_height, c.scale, c.seed_shear_modulus,
                              c.seed_poisson, c.glass_shear_modulus, c.glass_poisson, c.steel_shear_modulus, c.steel_poisson);
  for (const Interaction& i : {c.seed_seed, c.seed_glass, c.seed_steel})
    t += fmt::format("{:a} {:a} {:a} {:a}|", i.restitution, i.friction, i.rolling_friction, i.rolling_damping);
  // Not the threads, frames or checkpoint cadence: they do not change a result (bit-identical).
  t += fmt::format("{} {:a} {}|{:a} {:a} {:a} {:a} {:a} {}|{:a} {:a} {:a}|{} {:a} {:a} {:a} {:a}|", rolling_model_name(c.rolling), c.size_sd,
                   c.size_classes, c.time_step_fraction, c.rest_speed, c.max_time, c.fill_margin, c.insert_fraction, c.seed,
                   c.bin_diameters, c.band_trim, c.moving_speed, drain_end_name(c.drain_end), c.converge_angle,
                   c.converge_window, c.moving_fraction, c.readout_every);
  return hex(fnv1a(t + clump_fingerprint_text(clump)));
}

PilingConfig piling_preset(const std::string& name, const std::string& what) {
  if (name == "paper") return PilingConfig{};
  if (name == "study") return study_piling_config();
  if (name == "quick") return quick_piling_config();
  throw Error(fmt::format("{} '{}' is unknown; use paper, study or quick", what, name));
}

namespace {
PilingConfig piling_config_from(const toml::table& root, const Reader& r, const PilingConfig& base);
}  // namespace

PilingConfig load_piling_config(const std::filesystem::path& path, const PilingConfig& base) {
  return config_from_file(piling_config_from, path, base);
}

PilingConfig parse_piling_config(const std::string& text, const std::string& origin, const PilingConfig& base) {
  return config_from_text(piling_config_from, text, origin, base);
}

void set_box_scale(PilingConfig& c, double scale, const std::string& what) {
  c.scale = checked(scale, box_scale_bound, what);
}

PilingConfig with_piling_value(const PilingConfig& base, const std::string& key, double value, const std::string& origin) {
  return config_with_value(piling_config_from, base, key, value, origin, "piling-config", "as in docs/piling.md: seed_seed.friction");
}

std::string piling_config_toml(const PilingConfig& c) {
  std::string t;
  const auto num = [](double v) { return fmt::format("{}", v); };  // shortest text that reads back to v
  t += "[box]\n";
  for (auto [k, v] : {std::pair{"length", c.length}, {"height", c.height}, {"width", c.width}, {"plate_width", c.plate_width},
                      {"panel_gap", c.panel_gap}, {"panel_speed", c.panel_speed}, {"fill_height", c.fill_height}, {"scale", c.scale}})
    t += fmt::format("{} = {}\n", k, num(v));
  t += fmt::format("\n[seed]\nshear_modulus = {}\npoisson_ratio = {}\nsize_sd = {}\nsize_classes = {}\n", num(c.seed_shear_modulus),
                   num(c.seed_poisson), num(c.size_sd), c.size_classes);
  t += fmt::format("\n[glass]\nshear_modulus = {}\npoisson_ratio = {}\n", num(c.glass_shear_modulus), num(c.glass_poisson));
  t += fmt::format("\n[steel]\nshear_modulus = {}\npoisson_ratio = {}\n", num(c.steel_shear_modulus), num(c.steel_poisson));
  for (auto [name, i] : {std::pair{"seed_seed", c.seed_seed}, {"seed_glass", c.seed_glass}, {"seed_steel", c.seed_steel}})
    t += fmt::format("\n[{}]\nrestitution = {}\nfriction = {}\nrolling_friction = {}\nrolling_damping = {}\n", name,
                     num(i.restitution), num(i.friction), num(i.rolling_friction), num(i.rolling_damping));
  t += fmt::format("\n[simulation]\nrolling_model = \"{}\"\n", rolling_model_name(c.rolling));
  for (auto [k, v] : {std::pair{"time_step_fraction", c.time_step_fraction}, {"rest_speed", c.rest_speed}, {"max_time", c.max_time},
                      {"fill_margin", c.fill_margin}, {"insert_fraction", c.insert_fraction}, {"frame_every", c.frame_every},
                      {"converge_angle", c.converge_angle}, {"converge_window", c.converge_window},
                      {"moving_fraction", c.moving_fraction}, {"readout_every", c.readout_every}})
    t += fmt::format("{} = {}\n", k, num(v));
  t += fmt::format("seed = {}\nthreads = {}\ndrain_end = \"{}\"\n", c.seed, c.threads, drain_end_name(c.drain_end));
  t += fmt::format("\n[readout]\nbin_diameters = {}\nband_trim = {}\nmoving_speed = {}\n", num(c.bin_diameters), num(c.band_trim),
                   num(c.moving_speed));
  return t;
}

namespace {
PilingConfig piling_config_from(const toml::table& root, const Reader& r, const PilingConfig& base) {
  r.only(root, "", {"box", "seed", "glass", "steel", "seed_seed", "seed_glass", "seed_steel", "simulation", "readout"});
  PilingConfig c = base;
  if (const auto* t = r.table(root, "", "box")) {
    r.only(*t, "box.", {"length", "height", "width", "plate_width", "panel_gap", "panel_speed", "fill_height", "scale"});
    c.length = r.number(*t, "box.", "length", c.length, 1e-3, 10.0);
    c.height = r.number(*t, "box.", "height", c.height, 1e-3, 10.0);
    c.width = r.number(*t, "box.", "width", c.width, 1e-3, 10.0);
    c.plate_width = r.number(*t, "box.", "plate_width", c.plate_width, 1e-4, 0.5 * c.length);
    c.panel_gap = r.number(*t, "box.", "panel_gap", c.panel_gap, 0.0, 0.1);
    c.panel_speed = r.number(*t, "box.", "panel_speed", c.panel_speed, 1e-3, 100.0);
    c.fill_height = r.number(*t, "box.", "fill_height", c.fill_height, 1e-4, 0.5 * c.height);
    c.scale = r.number(*t, "box.", "scale", c.scale, box_scale_bound);
  }
  r.seed_table(root, c.seed_shear_modulus, c.seed_poisson, c.size_sd, c.size_classes);
  for (auto [name, G, nu] : {std::tuple{"glass", &c.glass_shear_modulus, &c.glass_poisson},
                             std::tuple{"steel", &c.steel_shear_modulus, &c.steel_poisson}}) {
    const auto* t = r.table(root, "", name);
    if (!t) continue;
    const std::string at = std::string(name) + ".";
    r.only(*t, at, {"shear_modulus", "poisson_ratio"});
    *G = r.number(*t, at, "shear_modulus", *G, shear_modulus_bound);
    *nu = r.number(*t, at, "poisson_ratio", *nu, poisson_ratio_bound);
  }
  c.seed_seed = interaction(r, root, "seed_seed", c.seed_seed);
  c.seed_glass = interaction(r, root, "seed_glass", c.seed_glass);
  c.seed_steel = interaction(r, root, "seed_steel", c.seed_steel);
  if (const auto* t = r.table(root, "", "simulation")) {
    r.only(*t, "simulation.", {"rolling_model", "time_step_fraction", "rest_speed", "max_time", "fill_margin", "insert_fraction", "seed",
                               "frame_every", "threads", "drain_end", "converge_angle", "converge_window", "moving_fraction",
                               "readout_every"});
    c.rolling = r.rolling_model(*t, "simulation.", c.rolling);
    const std::string end = r.text(*t, "simulation.", "drain_end", std::string(drain_end_name(c.drain_end)));
    if (end == "converged") c.drain_end = DrainEnd::converged;
    else if (end == "rest") c.drain_end = DrainEnd::rest;
    else r.fail("simulation.drain_end", "'" + end + "' is not one of converged, rest");
    c.converge_angle = r.number(*t, "simulation.", "converge_angle", c.converge_angle, 0.01, 10.0);
    c.converge_window = r.number(*t, "simulation.", "converge_window", c.converge_window, 0.01, 10.0);
    c.moving_fraction = r.number(*t, "simulation.", "moving_fraction", c.moving_fraction, 0.0, 1.0);
    c.readout_every = r.number(*t, "simulation.", "readout_every", c.readout_every, 1e-4, 1.0);
    c.time_step_fraction = r.number(*t, "simulation.", "time_step_fraction", c.time_step_fraction, 0.01, 0.4);
    c.rest_speed = r.number(*t, "simulation.", "rest_speed", c.rest_speed, 1e-6, 1.0);
    c.max_time = r.number(*t, "simulation.", "max_time", c.max_time, 0.01, 1e4);
    c.fill_margin = r.number(*t, "simulation.", "fill_margin", c.fill_margin, 1.0, 3.0);
    c.insert_fraction = r.number(*t, "simulation.", "insert_fraction", c.insert_fraction, 0.02, 0.25);
    c.seed = static_cast<std::uint64_t>(r.whole(*t, "simulation.", "seed", static_cast<double>(c.seed), 0.0, 1e15));
    c.frame_every = r.number(*t, "simulation.", "frame_every", c.frame_every, 1e-4, 100.0);
    c.threads = static_cast<int>(r.whole(*t, "simulation.", "threads", c.threads, 0.0, 256.0));
  }
  if (const auto* t = r.table(root, "", "readout")) {
    r.only(*t, "readout.", {"bin_diameters", "band_trim", "moving_speed"});
    c.bin_diameters = r.number(*t, "readout.", "bin_diameters", c.bin_diameters, 0.1, 10.0);
    c.band_trim = r.number(*t, "readout.", "band_trim", c.band_trim, 0.0, 0.45);
    c.moving_speed = r.number(*t, "readout.", "moving_speed", c.moving_speed, 1e-6, 10.0);
  }
  if (c.readout_every > c.converge_window) r.fail("simulation.readout_every", "must not exceed simulation.converge_window");
  if (2 * c.plate_width >= c.length) r.fail("box.plate_width", "two plates must leave an opening (2 plate_width < length)");
  return c;
}
}  // namespace

}  // namespace clumpkit::dem
