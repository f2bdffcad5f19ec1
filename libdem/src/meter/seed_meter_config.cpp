// The seed meter's TOML config (docs/seed-meter.md): [device] the paper's values, [design] ours,
// [seed], [steel], [seed_seed], [seed_steel], [run], [field]. SI units; the angle in degrees.
#include "clumpkit/dem/meter/seed_meter.hpp"

#include "engine/clump_fingerprint.hpp"
#include "clumpkit/hash.hpp"
#include "engine/toml_reader.hpp"

#include <fmt/format.h>

#include <numbers>

namespace clumpkit::dem {
namespace {

MeterConfig meter_config_from(const toml::table& root, const Reader& r, const MeterConfig& base) {
  r.only(root, "", {"device", "design", "seed", "steel", "seed_seed", "seed_steel", "run", "field"});
  MeterConfig c = base;
  if (const auto* t = r.table(root, "", "device")) {
    r.only(*t, "device.", {"plate_length", "plate_width", "plate_thickness", "oscillation_angle_deg", "opening_time", "clearance"});
    c.plate_length = r.number(*t, "device.", "plate_length", c.plate_length, 1e-3, 1.0);
    c.plate_width = r.number(*t, "device.", "plate_width", c.plate_width, 1e-3, 1.0);
    c.plate_thickness = r.number(*t, "device.", "plate_thickness", c.plate_thickness, 1e-4, 0.05);
    c.oscillation_angle_deg = r.number(*t, "device.", "oscillation_angle_deg", c.oscillation_angle_deg, 0.5, 60.0);
    c.opening_time = r.number(*t, "device.", "opening_time", c.opening_time, 1e-3, 10.0);
    c.clearance = r.number(*t, "device.", "clearance", c.clearance, -0.1, 0.1);
  }
  if (const auto* t = r.table(root, "", "design")) {
    r.only(*t, "design.", {"pivot_to_wall", "hole_width", "hole_spacing", "return_time", "period", "sensor_drop", "hopper_height"});
    c.pivot_to_wall = r.number(*t, "design.", "pivot_to_wall", c.pivot_to_wall, 1e-3, 1.0);
    c.hole_width = r.number(*t, "design.", "hole_width", c.hole_width, 1e-4, 1.0);
    c.hole_spacing = r.number(*t, "design.", "hole_spacing", c.hole_spacing, 1e-4, 1.0);
    c.return_time = r.number(*t, "design.", "return_time", c.return_time, 1e-3, 10.0);
    c.period = r.number(*t, "design.", "period", c.period, 2e-3, 100.0);
    c.sensor_drop = r.number(*t, "design.", "sensor_drop", c.sensor_drop, 1e-4, 1.0);
    c.hopper_height = r.number(*t, "design.", "hopper_height", c.hopper_height, 1e-3, 1.0);
  }
  r.seed_table(root, c.seed_shear_modulus, c.seed_poisson, c.size_sd, c.size_classes);
  if (const auto* t = r.table(root, "", "steel")) {
    r.only(*t, "steel.", {"shear_modulus", "poisson_ratio"});
    c.steel_shear_modulus = r.number(*t, "steel.", "shear_modulus", c.steel_shear_modulus, shear_modulus_bound);
    c.steel_poisson = r.number(*t, "steel.", "poisson_ratio", c.steel_poisson, poisson_ratio_bound);
  }
  for (auto [name, i] : {std::pair{"seed_seed", &c.seed_seed}, std::pair{"seed_steel", &c.seed_steel}})
    if (const auto* t = r.table(root, "", name)) {
      r.only(*t, std::string(name) + ".", {"restitution", "friction", "rolling_friction", "rolling_damping"});
      *i = r.interaction(*t, std::string(name) + ".", *i);
    }
  if (const auto* t = r.table(root, "", "run")) {
    r.only(*t, "run.", {"seeds", "oscillations", "time_step_fraction", "insert_fraction", "rest_speed", "max_fill_time", "seed",
                        "threads", "frame_every", "rolling_model"});
    c.seeds = static_cast<int>(r.whole(*t, "run.", "seeds", c.seeds, 10, 1e6));
    c.oscillations = static_cast<int>(r.whole(*t, "run.", "oscillations", c.oscillations, 2, 10000));
    c.time_step_fraction = r.number(*t, "run.", "time_step_fraction", c.time_step_fraction, 0.01, 0.4);
    c.insert_fraction = r.number(*t, "run.", "insert_fraction", c.insert_fraction, 0.02, 0.25);
    c.rest_speed = r.number(*t, "run.", "rest_speed", c.rest_speed, 1e-6, 1.0);
    c.max_fill_time = r.number(*t, "run.", "max_fill_time", c.max_fill_time, 0.05, 100.0);
    c.seed = static_cast<std::uint64_t>(r.whole(*t, "run.", "seed", static_cast<double>(c.seed), 0.0, 1e15));
    c.threads = static_cast<int>(r.whole(*t, "run.", "threads", c.threads, 0.0, 256.0));
    c.frame_every = r.number(*t, "run.", "frame_every", c.frame_every, 0.0, 100.0);
    c.rolling = r.rolling_model(*t, "run.", c.rolling);
  }
  if (const auto* t = r.table(root, "", "field")) {
    r.only(*t, "field.", {"working_speed", "row_spacing"});
    c.working_speed = r.number(*t, "field.", "working_speed", c.working_speed, 1e-3, 100.0);
    c.row_spacing = r.number(*t, "field.", "row_spacing", c.row_spacing, 1e-3, 100.0);
  }
  check_meter_config(c, r.file);
  return c;
}

}  // namespace

double MeterConfig::angle() const { return oscillation_angle_deg * std::numbers::pi / 180; }

void check_meter_config(const MeterConfig& c, const std::string& origin) {
  const auto fail = [&](const std::string& key, const std::string& what) { throw Error(fmt::format("{}: {}: {}", origin, key, what)); };
  if (!(c.pivot_to_wall < c.plate_length - 1e-3))
    fail("design.pivot_to_wall", fmt::format("{:g} m leaves no tongue outside the front wall (plate_length {:g} m); make it shorter than the plate by 1 mm or more",
                                             c.pivot_to_wall, c.plate_length));
  if (!(c.hole_spacing >= c.hole_width))
    fail("design.hole_spacing", fmt::format("the two holes ({:g} m wide, centres {:g} m apart) overlap; space them at least a hole width apart",
                                            c.hole_width, c.hole_spacing));
  if (!(c.hole_spacing + c.hole_width <= c.plate_width))
    fail("design.hole_width", fmt::format("two holes {:g} m wide with centres {:g} m apart do not fit the plate's width {:g} m", c.hole_width,
                                          c.hole_spacing, c.plate_width));
  if (!(c.stroke() <= c.period))
    fail("design.period", fmt::format("{:g} s is shorter than the stroke (opening_time {:g} s + return_time {:g} s)", c.period, c.opening_time,
                                      c.return_time));
  if (c.clearance + c.pivot_to_wall * std::tan(c.angle()) <= 0)  // the plate's face crosses the wall at -pivot_to_wall tan(angle)
    fail("device.clearance", fmt::format("{:g} mm: the holes never open (the plate drops only {:.1f} mm at the wall at {:g}°); raise the "
                                         "clearance or the angle",
                                         c.clearance * 1e3, c.pivot_to_wall * std::tan(c.angle()) * 1e3, c.oscillation_angle_deg));
}

std::string meter_config_toml(const MeterConfig& c) {
  const auto num = [](double v) { return fmt::format("{}", v); };  // shortest text that reads back to v
  std::string t = "[device]\n";
  for (auto [k, v] : {std::pair{"plate_length", c.plate_length}, {"plate_width", c.plate_width}, {"plate_thickness", c.plate_thickness},
                      {"oscillation_angle_deg", c.oscillation_angle_deg}, {"opening_time", c.opening_time}, {"clearance", c.clearance}})
    t += fmt::format("{} = {}\n", k, num(v));
  t += "\n[design]\n";
  for (auto [k, v] : {std::pair{"pivot_to_wall", c.pivot_to_wall}, {"hole_width", c.hole_width}, {"hole_spacing", c.hole_spacing},
                      {"return_time", c.return_time}, {"period", c.period}, {"sensor_drop", c.sensor_drop},
                      {"hopper_height", c.hopper_height}})
    t += fmt::format("{} = {}\n", k, num(v));
  t += fmt::format("\n[seed]\nshear_modulus = {}\npoisson_ratio = {}\nsize_sd = {}\nsize_classes = {}\n", num(c.seed_shear_modulus),
                   num(c.seed_poisson), num(c.size_sd), c.size_classes);
  t += fmt::format("\n[steel]\nshear_modulus = {}\npoisson_ratio = {}\n", num(c.steel_shear_modulus), num(c.steel_poisson));
  for (auto [name, i] : {std::pair{"seed_seed", c.seed_seed}, {"seed_steel", c.seed_steel}})
    t += fmt::format("\n[{}]\nrestitution = {}\nfriction = {}\nrolling_friction = {}\nrolling_damping = {}\n", name, num(i.restitution),
                     num(i.friction), num(i.rolling_friction), num(i.rolling_damping));
  t += fmt::format("\n[run]\nseeds = {}\noscillations = {}\ntime_step_fraction = {}\ninsert_fraction = {}\nrest_speed = {}\n"
                   "max_fill_time = {}\nseed = {}\nthreads = {}\nframe_every = {}\nrolling_model = \"{}\"\n",
                   c.seeds, c.oscillations, num(c.time_step_fraction), num(c.insert_fraction), num(c.rest_speed), num(c.max_fill_time), c.seed,
                   c.threads, num(c.frame_every), rolling_model_name(c.rolling));
  t += fmt::format("\n[field]\nworking_speed = {}\nrow_spacing = {}\n", num(c.working_speed), num(c.row_spacing));
  return t;
}

std::string meter_fingerprint(const MeterConfig& c, const shape::Clump& clump) {
  MeterConfig same = c;
  same.threads = 0, same.frame_every = 0;  // they do not change a result
  std::string t = meter_config_toml(same);
  return hex(fnv1a(t + clump_fingerprint_text(clump)));
}

MeterConfig load_meter_config(const std::filesystem::path& path, const MeterConfig& base) {
  return config_from_file(meter_config_from, path, base);
}

MeterConfig parse_meter_config(const std::string& text, const std::string& origin, const MeterConfig& base) {
  return config_from_text(meter_config_from, text, origin, base);
}

MeterConfig with_meter_value(const MeterConfig& base, const std::string& key, double value, const std::string& origin) {
  return config_with_value(meter_config_from, base, key, value, origin, "meter-config", "as in docs/seed-meter.md: device.clearance");
}

}  // namespace clumpkit::dem
