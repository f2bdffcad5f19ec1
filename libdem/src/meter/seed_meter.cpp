// The oscillating seed meter's run (seed_meter.hpp): fill the hopper, let it settle, swing the
// plate `oscillations` times, count the seeds passing the sensor in each oscillation.
#include "clumpkit/dem/engine/neighbour_list.hpp"
#include "clumpkit/dem/meter/seed_meter.hpp"

#include "clumpkit/atomic_file.hpp"
#include "clumpkit/dem/engine/insertion.hpp"
#include "clumpkit/dem/engine/output.hpp"
#include "clumpkit/dem/engine/step.hpp"
#include "clumpkit/dem/engine/time_step.hpp"
#include "clumpkit/dem/engine/world_measures.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/input_file.hpp"
#include "clumpkit/shape/clump_metrics.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

namespace clumpkit::dem {
namespace {

constexpr int seed_material = 0, steel = 1;
using P = PilingProtocol;  // the same run protocol as the piling test: gravity, settling, checks, the overlap floor
constexpr double g = P::gravity;

// The phase (s after a stroke starts) with the fewest crossings, by 5 ms bins of the period.
double window_phase(const std::vector<CountEvent>& events, double start, double period) {
  const int bins = std::max(1, static_cast<int>(std::lround(period / 5e-3)));
  std::vector<int> n(static_cast<std::size_t>(bins), 0);
  for (const auto& e : events)
    if (e.time >= start) ++n[static_cast<std::size_t>(std::min(bins - 1, static_cast<int>(std::fmod(e.time - start, period) / period * bins)))];
  const auto quiet = std::min_element(n.begin(), n.end()) - n.begin();
  return (static_cast<double>(quiet) + 0.5) * period / bins;
}

clumpkit::Error blow_up(const World& w, const std::string& what, const MeterConfig& c) {
  return Error(fmt::format("the meter run blew up at t = {:.4g} s ({}); lower run.time_step_fraction (now {:g}) or raise the seed's "
                           "shear modulus (seed.shear_modulus)", w.time, what, c.time_step_fraction));
}

// A seed crushed beyond the overlap limit, where Hertz's law no longer holds, is cut: the plate
// closing a hole on the seeds in it presses them against the hole's edge and each other, and
// shears them, as the paper's seeds were ("some sesame seeds were cut while falling from the seed
// exit hole"). Every seed in such a contact (with a wall or with another seed: a chain of caught
// seeds) leaves the world, uncounted, at the time it is cut.
void cut_crushed_seeds(World& w, double limit, std::vector<double>& cut_times, const MeterConfig& c) {
  const std::vector<DeepOverlap> crushed = overlaps_beyond(w, limit);
  if (crushed.empty()) throw blow_up(w, fmt::format("an overlap beyond {:.0f} % of a radius that no contact shows", 100 * limit), c);
  std::vector<char> cut(w.bodies.size(), 0);
  for (const DeepOverlap& o : crushed) {
    cut[static_cast<std::size_t>(w.spheres[o.sphere].body)] = 1;
    if (o.partner >= 0) cut[static_cast<std::size_t>(w.spheres[o.partner].body)] = 1;
  }
  for (char k : cut)
    if (k) cut_times.push_back(w.time);
  remove_bodies(w, cut);
}

}  // namespace

MeterPlan plan_meter(const MeterConfig& c, const shape::Clump& clump) {
  check_meter_config(c, "the meter config");
  if (clump.spheres.empty() || !(clump.union_unit.volume > 0)) throw Error("the clump has no spheres");
  MeterPlan p;
  p.scales = size_class_scales(c.size_sd, c.size_classes);  // the piling test's classes
  const double s_max = *std::max_element(p.scales.begin(), p.scales.end()), s_min = *std::min_element(p.scales.begin(), p.scales.end());
  p.reach = body_template(clump).bounding_radius() * s_max;
  // A hole narrower than a third of the seed's longest extent passes no seed (sesame: W/L = 0.57).
  if (c.hole_width < 2 * p.reach * 0.3)
    throw Error(fmt::format("the holes ({:.2f} mm wide) are narrower than a third of the seed's length ({:.2f} mm): no seed passes; widen "
                            "design.hole_width", c.hole_width * 1e3, 2 * p.reach * 1e3));
  const double area = c.plate_width * c.pivot_to_wall, v = clump.union_unit.volume;
  p.insert_top = P::insert_gap + 2 * p.reach + c.seeds * v / (c.insert_fraction * area);
  if (p.insert_top > 1.0)
    throw Error(fmt::format("{} seeds need an insertion region {:.0f} mm tall over the hopper's {:.0f} x {:.0f} mm; use fewer seeds "
                            "(run.seeds) or a larger hopper", c.seeds, p.insert_top * 1e3, c.plate_width * 1e3, c.pivot_to_wall * 1e3));
  p.geometry = meter_geometry(c, p.reach, p.insert_top);
  p.time_step = c.time_step_fraction * shape::rayleigh_time_step(clump.min_radius() * s_min, clump.density, c.seed_shear_modulus, c.seed_poisson);
  p.fall_time = std::sqrt(2 * p.insert_top / g);
  return p;
}

namespace {

// The device and its seeds: the hopper's planes, the plate and the front wall, the seeds
// inserted into the hopper (how many fitted said in r).
World build_meter_world(const MeterConfig& c, const shape::Clump& clump, const BodyTemplate& tpl, const MeterPlan& plan,
                        MeterResult& r) {
  const MeterGeometry& geo = plan.geometry;
  World w;
  w.threads = c.threads;
  w.materials = {{{youngs_modulus(c.seed_shear_modulus, c.seed_poisson), c.seed_poisson}, clump.density},
                 {{youngs_modulus(c.steel_shear_modulus, c.steel_poisson), c.steel_poisson}, P::steel_density}};
  set_interaction(w, seed_material, seed_material, c.seed_seed);
  set_interaction(w, seed_material, steel, c.seed_steel);
  set_interaction(w, steel, steel, {});
  w.rolling = c.rolling;
  w.gravity = {0, 0, -g};
  w.planes = geo.planes;
  w.meshes = {geo.plate, geo.front};
  Insertion how;
  how.lo = geo.hopper_lo;
  how.hi = geo.hopper_hi;
  how.count = c.seeds;
  how.size_classes = plan.scales;
  how.seed = c.seed;
  how.material = seed_material;
  how.max_attempts_per_body = P::insertion_tries;
  const int got = insert_bodies(w, tpl, how).inserted;
  if (got < c.seeds) r.notes.push_back(fmt::format("only {} of {} seeds fitted the insertion region", got, c.seeds));
  r.seeds = got;
  r.spheres = static_cast<int>(w.spheres.size());
  w.dt = plan.time_step;
  r.time_step = w.dt;
  return w;
}

// The sensor: a counter plane at the sensor's height, and the mass of each seed it counted,
// taken as it is counted (the seed leaves the world later).
struct Sensor {
  std::vector<Counter> counters;
  CounterState seen;
  std::vector<double> masses;  // per event

  Sensor(const World& w, double z) : counters(1) {
    counters[0].name = "sensor";
    counters[0].point = {0, 0, z};
    update_counters(w, counters, seen);
  }
  void update(const World& w) {
    update_counters(w, counters, seen);
    while (masses.size() < seen.events.size()) {
      const std::uint64_t id = seen.events[masses.size()].body;
      const auto it = std::find_if(w.bodies.begin(), w.bodies.end(), [id](const Body& b) { return b.id == id; });
      masses.push_back(it == w.bodies.end() ? NAN : it->mass);
    }
  }
};

// Seeds past the sensor are done: they leave the world (they would fall for ever).
void remove_fallen_seeds(World& w, double below) {
  std::vector<char> gone(w.bodies.size(), 0);
  bool any = false;
  for (std::size_t b = 0; b < w.bodies.size(); ++b)
    if (w.bodies[b].x.z() < below) gone[b] = 1, any = true;
  if (any) remove_bodies(w, gone);
}

// The fill's end, on a check step: once it has settled (or at max_fill_time) the plate starts
// to swing; `start` and `end` are set then (one period more than the oscillations: the last
// one's seeds are still falling).
struct FillWatch {
  double quiet_since = -1, start = -1, end = INFINITY;

  void check(World& w, const MeterConfig& c, double fall, MeterResult& r) {
    if (start >= 0) return;
    const double speed = rms_speed(w);
    if (speed >= c.rest_speed) quiet_since = -1;
    else if (quiet_since < 0) quiet_since = w.time;
    const bool settled = w.time > fall && quiet_since >= 0 && w.time - quiet_since >= P::settle_window;
    if (!settled && w.time < c.max_fill_time) return;
    if (!settled)
      r.notes.push_back(fmt::format("the fill had not settled at t = {:.2f} s (rms speed {:.3g} m/s); the oscillations started anyway",
                                    w.time, speed));
    start = w.time;
    w.meshes[0].motion.angle_profile = plate_angle_profile(c, start);
    end = start + (c.oscillations + 1) * c.period;
  }
};

}  // namespace

// Fill the hopper, let it settle, swing the plate, count the seeds at the sensor; seeds crushed
// beyond the overlap limit are cut, seeds past the sensor leave. Checked every simulated ms.
MeterResult run_meter(const MeterConfig& c, const shape::Clump& clump, const MeterControl& control) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  const MeterPlan plan = plan_meter(c, clump);
  const double s_min = *std::min_element(plan.scales.begin(), plan.scales.end());
  const BodyTemplate tpl = body_template(clump);
  MeterResult r;
  World w = build_meter_world(c, clump, tpl, plan, r);
  Sensor sensor(w, plan.geometry.sensor_z);
  std::optional<FrameSeries> frames;
  if (!control.dir.empty() && c.frame_every > 0) {
    std::filesystem::create_directories(control.dir / "frames");
    frames.emplace(control.dir / "frames", "frame");
  }
  double next_frame = 0;
  const int check_every = std::max(1, static_cast<int>(std::lround(P::rest_check_every / w.dt)));
  // Seeds land at the plate tip's speed at most (angle / opening time x plate length), or after their fall.
  const double impact = std::max(c.angle() / std::min(c.opening_time, c.return_time) * c.plate_length, std::sqrt(2 * g * plan.insert_top));
  const double limit = overlap_limit(P::overlap_limit, tpl.mass * s_min * s_min * s_min, clump.min_radius() * s_min,
                                     w.materials[seed_material].elastic, impact);
  double max_overlap = 0;
  std::vector<double> cut_times;  // one per seed cut
  FillWatch fill;
  const double expected = plan.fall_time + 0.15 + (c.oscillations + 1) * c.period;
  for (long n = 1;; ++n) {
    if (frames && w.time >= next_frame - 0.5 * w.dt) frames->write(w), next_frame += c.frame_every;
    step(w);
    r.sphere_steps += static_cast<long>(w.spheres.size());
    if (w.max_overlap_ratio > limit) cut_crushed_seeds(w, limit, cut_times, c);
    sensor.update(w);
    if (n % check_every) continue;
    bool finite = true;
    for (const auto& b : w.bodies) finite = finite && b.x.allFinite() && b.v.allFinite();
    if (!finite) throw blow_up(w, "a non-finite state", c);
    max_overlap = std::max(max_overlap, w.max_overlap_ratio);
    remove_fallen_seeds(w, plan.geometry.sensor_z - 2 * plan.reach);
    fill.check(w, c, plan.fall_time, r);
    if (control.progress) {
      const int k = fill.start < 0 ? -1 : std::min(c.oscillations, static_cast<int>((w.time - fill.start) / c.period) + 1);
      control.progress({fill.start < 0 ? "fill" : fmt::format("oscillation {}/{}", k, c.oscillations), w.time, expected, elapsed(),
                        static_cast<int>(sensor.seen.events.size())});
    }
    if (w.time >= fill.end) break;
  }
  if (frames) frames->write(w);
  if (!control.dir.empty()) write_file_atomically(control.dir / "crossings.csv", count_events_csv(sensor.counters, sensor.seen));
  tally_meter(c, {.start = fill.start, .crossings = sensor.seen.events, .masses = sensor.masses, .cut_times = cut_times, .cut_limit = limit}, r);
  r.left_in_hopper = 0;
  for (const auto& b : w.bodies)
    ++(b.x.y() < 0 ? r.left_in_hopper : r.outside);
  if (max_overlap > P::overlap_limit)
    r.notes.push_back(fmt::format("the largest overlap was {:.0f} % of a sphere's radius (impacts up to {:.2f} m/s): Hertz's law is rough "
                                  "there; a stiffer seed (seed.shear_modulus) keeps contacts smaller", 100 * max_overlap, impact));
  r.simulated_seconds = w.time;
  r.wall_seconds = elapsed();
  return r;
}

void tally_meter(const MeterConfig& c, const MeterRecord& record, MeterResult& r) {
  // Counts per oscillation: the seeds of one stroke reach the sensor as a burst some time after it
  // (they slide off the tongue and fall), so each oscillation's window starts at the quietest phase
  // of the period: the crossing times folded modulo the period into 5 ms bins, the emptiest bin
  // (the first of equals). A crossing at t belongs to oscillation floor((t - start - phase) / period).
  const double start = record.start;
  r.oscillation_start = start;
  r.window_phase = window_phase(record.crossings, start, c.period);
  r.counts.assign(c.oscillations, 0);
  r.masses.assign(c.oscillations, 0);
  r.passed = static_cast<int>(record.crossings.size());
  r.leaked_during_fill = 0;
  double counted_mass = 0;
  for (std::size_t i = 0; i < record.crossings.size(); ++i) {
    const double k = std::floor((record.crossings[i].time - start - r.window_phase) / c.period);
    if (k < 0) ++r.leaked_during_fill;
    else if (k < c.oscillations) {
      ++r.counts[static_cast<std::size_t>(k)];
      r.masses[static_cast<std::size_t>(k)] += record.masses[i];
      counted_mass += record.masses[i];
    }
  }
  double sum = 0;
  for (int k : r.counts) sum += k;
  r.mean = sum / c.oscillations;
  double ss = 0;
  for (int k : r.counts) ss += (k - r.mean) * (k - r.mean);
  r.variance = ss / (c.oscillations - 1);
  const double flow = counted_mass / (c.oscillations * c.period);  // kg/s
  r.flow_g_per_min = flow * 1e3 * 60;
  r.seeding_kg_per_ha = flow / (c.working_speed * c.row_spacing) * 1e4;  // kg/m^2 -> kg/ha
  r.cut = static_cast<int>(record.cut_times.size());
  r.cut_counts.assign(c.oscillations, 0);
  r.cut_during_fill = 0;
  for (double t : record.cut_times) {  // by the stroke that cut them
    const double k = std::floor((t - start) / c.period);
    if (start < 0 || k < 0) ++r.cut_during_fill;
    else if (k < c.oscillations) ++r.cut_counts[static_cast<std::size_t>(k)];
  }
  if (r.cut > 0)
    r.notes.push_back(fmt::format("{} {} cut ({} during the fill): pressed into a wall or another seed by more than {:.0f} % of a "
                                  "radius, where Hertz's law no longer holds (the plate closing a hole on the seeds in it), they left the "
                                  "world uncounted; the paper's seeds were cut at the holes too", r.cut, r.cut == 1 ? "seed was" : "seeds were", r.cut_during_fill,
                                  100 * record.cut_limit));
  if (r.leaked_during_fill > 0)
    r.notes.push_back(fmt::format("{} {} the sensor during the fill (the holes stand open {:.1f} mm above the plate at rest): "
                                  "not counted in any oscillation", r.leaked_during_fill, r.leaked_during_fill == 1 ? "seed passed" : "seeds passed",
                                  c.clearance * 1e3));
}

std::string meter_result_json(const MeterResult& r, const MeterConfig& c) {
  nlohmann::json j;
  j["counts_per_oscillation"] = r.counts;
  j["mass_per_oscillation_g"] = nlohmann::json::array();
  for (double m : r.masses) j["mass_per_oscillation_g"].push_back(m * 1e3);
  j["mean"] = r.mean;
  j["variance"] = r.variance;
  j["oscillations"] = c.oscillations;
  j["flow_g_per_min"] = r.flow_g_per_min;
  j["seeding_kg_per_ha"] = r.seeding_kg_per_ha;
  j["leaked_during_fill"] = r.leaked_during_fill;
  j["cut_per_oscillation"] = r.cut_counts;
  j["cut"] = r.cut;
  j["cut_during_fill"] = r.cut_during_fill;
  j["passed"] = r.passed;
  j["seeds"] = r.seeds;
  j["spheres"] = r.spheres;
  j["left_in_hopper"] = r.left_in_hopper;
  j["outside"] = r.outside;
  j["oscillation_start_s"] = r.oscillation_start;
  j["window_phase_s"] = r.window_phase;
  j["simulated_seconds"] = r.simulated_seconds;
  j["wall_seconds"] = r.wall_seconds;
  j["time_step"] = r.time_step;
  j["sphere_steps"] = r.sphere_steps;
  j["device"] = {{"clearance_mm", c.clearance * 1e3}, {"oscillation_angle_deg", c.oscillation_angle_deg}, {"opening_time_s", c.opening_time},
                 {"return_time_s", c.return_time}, {"period_s", c.period}, {"hole_width_mm", c.hole_width * 1e3},
                 {"pivot_to_wall_mm", c.pivot_to_wall * 1e3}, {"working_speed_m_s", c.working_speed}, {"row_spacing_m", c.row_spacing}};
  j["notes"] = r.notes;
  return j.dump(2) + "\n";
}

MeterResult read_meter_result(const std::filesystem::path& path) {
  const std::string text = read_input_file(path, 16u << 20, "meter result");
  try {
    const auto j = nlohmann::json::parse(text);
    MeterResult r;
    r.counts = j.at("counts_per_oscillation").get<std::vector<int>>();
    for (double m : j.at("mass_per_oscillation_g").get<std::vector<double>>()) r.masses.push_back(m * 1e-3);
    r.mean = j.at("mean"), r.variance = j.at("variance"), r.flow_g_per_min = j.at("flow_g_per_min");
    r.seeding_kg_per_ha = j.at("seeding_kg_per_ha"), r.leaked_during_fill = j.at("leaked_during_fill");
    r.passed = j.at("passed");
    r.cut_counts = j.value("cut_per_oscillation", std::vector<int>(r.counts.size(), 0));  // absent before the cut rule
    r.cut = j.value("cut", 0), r.cut_during_fill = j.value("cut_during_fill", 0);
    r.seeds = j.at("seeds"), r.spheres = j.at("spheres"), r.left_in_hopper = j.at("left_in_hopper");
    r.outside = j.at("outside");
    r.oscillation_start = j.at("oscillation_start_s"), r.window_phase = j.at("window_phase_s"), r.simulated_seconds = j.at("simulated_seconds");
    r.wall_seconds = j.at("wall_seconds"), r.time_step = j.at("time_step"), r.sphere_steps = j.at("sphere_steps");
    r.notes = j.at("notes").get<std::vector<std::string>>();
    if (r.masses.size() != r.counts.size()) throw Error("counts and masses differ in length");
    return r;
  } catch (const std::exception& e) {
    throw Error(fmt::format("{} is not a meter result ({}); delete it to run the meter again", path.string(), e.what()));
  }
}

std::string meter_counts_csv(const MeterResult& r) {
  std::string out = "oscillation,count,mass_g\n";
  for (std::size_t k = 0; k < r.counts.size(); ++k) out += fmt::format("{},{},{:.6g}\n", k + 1, r.counts[k], r.masses[k] * 1e3);
  return out;
}

}  // namespace clumpkit::dem
