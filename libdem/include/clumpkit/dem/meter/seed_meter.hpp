#pragma once
// The paper's second validation (sesame-dem-paper.txt, "Verification of the oscillating seed
// metering device"): a hopper whose floor is a mild-steel plate 57 x 22 x 1.5 mm that swings
// down through the oscillation angle in the opening time and back (the spring return); two exit
// holes in the front wall; the clearance cl, the height of the holes' upper edge above the
// plate's upper face at its top position. Seeds that pass a hole ride the plate's tongue out and
// fall past a sensor plane, where each is counted once (a dem::Counter); the counts per
// oscillation, their mean and variance, the flow rate and the seeding rate are the result.
//
// What the paper gives: the plate, the angle, the opening time, the clearance, the steel. What
// it does not (its Figure 5 is a photograph): the hopper, the holes, the pivot, the return
// stroke, the period, the sensor. Our choices, each a key of MeterConfig with its reason in
// docs/seed-meter.md: the plate is the hopper's floor, hinged at the hopper's back wall, and
// reaches through the front wall as a tongue; the holes are two rectangles side by side in the
// front wall, reaching down below the plate's lowest position, so that the plate closes them up
// to the clearance at its top and opens them by pivot_to_wall tan(angle) more at the bottom of its
// stroke (a negative clearance opens only during the stroke).
#include "clumpkit/dem/engine/counter.hpp"
#include "clumpkit/dem/piling/piling.hpp"
#include "clumpkit/dem/engine/world.hpp"
#include "clumpkit/shape/clump.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace clumpkit::dem {

struct MeterConfig {
  // The paper's (Figure 5 and Table 3; the optimum: 9 mm, 20°, 0.022 s).
  double plate_length = 0.057, plate_width = 0.022, plate_thickness = 0.0015;  // m
  double oscillation_angle_deg = 20;  // the down stroke
  double opening_time = 0.025;        // s, the down stroke's duration
  double clearance = 0.008;           // m, Table 3's centre level
  // Ours (docs/seed-meter.md says why).
  double pivot_to_wall = 0.047;   // m from the hinge to the front wall; the tongue is plate_length - this
  double hole_width = 0.004;      // m, each of the two holes: two seed widths (the paper's "simultaneous ejection of two seeds")
  double hole_spacing = 0.011;    // m between the holes' centres, about the plate's middle
  double return_time = 0.025;     // s, the spring's up stroke
  double period = 0.17;           // s from one down stroke to the next (the paper's 3.58 g/min at 3.8 seeds)
  double sensor_drop = 0.005;     // m below the tongue's lowest point
  double hopper_height = 0.04;    // m: the front wall's top above the plate (the seeds' fill reaches higher: it does too)
  // The seeds and the contacts: the piling test's starting set (dem-force-laws.md), G 10 MPa (the
  // plate's strokes hit seeds at up to 0.8 m/s: a softer seed would overlap beyond a fifth of a radius).
  double seed_shear_modulus = PilingConfig{}.seed_shear_modulus, seed_poisson = PilingConfig{}.seed_poisson;
  double steel_shear_modulus = PilingConfig{}.steel_shear_modulus, steel_poisson = PilingConfig{}.steel_poisson;
  Interaction seed_seed = PilingConfig{}.seed_seed;
  Interaction seed_steel = PilingConfig{}.seed_steel;
  RollingModel rolling = PilingConfig{}.rolling;
  double size_sd = PilingConfig{}.size_sd;
  int size_classes = PilingConfig{}.size_classes;
  // The run.
  int seeds = 1500;              // in the hopper (the paper's run: 11,947)
  int oscillations = 10;
  double time_step_fraction = 0.3;
  double insert_fraction = 0.12;
  double rest_speed = 0.01;      // m/s: the fill is settled when sqrt(2 KE / M) stays below it for 0.05 s
  double max_fill_time = 1.0;    // s: oscillations start then even if the fill has not settled (said)
  std::uint64_t seed = 1;
  int threads = 0;
  double frame_every = 0;        // s between VTP frames; 0: none
  // The field (the seeding rate): 8 km/h, and the row width that turns the paper's 3.58 g/min
  // into its 2.7 kg/ha.
  double working_speed = 8 / 3.6;  // m/s
  double row_spacing = 0.10;       // m

  double angle() const;                  // rad
  double tongue() const { return plate_length - pivot_to_wall; }
  double stroke() const { return opening_time + return_time; }
};

// Reads a TOML config (docs/seed-meter.md); keys not given keep `base`'s values; unknown keys and
// out-of-range values name the key, and so does a device that cannot be built (a stroke longer
// than the period, holes wider than the plate, ...).
MeterConfig load_meter_config(const std::filesystem::path& path, const MeterConfig& base = {});
MeterConfig parse_meter_config(const std::string& text, const std::string& origin, const MeterConfig& base = {});
// `base` with one value set by its key ("device.clearance"), checked as the file's reader checks it.
MeterConfig with_meter_value(const MeterConfig& base, const std::string& key, double value, const std::string& origin);
// Every key of the config as TOML that load_meter_config reads back to the same config.
std::string meter_config_toml(const MeterConfig& c);
// A hash of every value that changes a run (not the threads or the frames) and of the clump.
std::string meter_fingerprint(const MeterConfig& c, const shape::Clump& clump);
// The device's own checks (the readers call it).
void check_meter_config(const MeterConfig& c, const std::string& origin);

// The walls: the plate (hinged, with its angle profile set by the run), the front wall with its
// two holes, as triangle meshes (m); the side and back walls are planes.
struct MeterGeometry {
  MeshWall plate, front;
  std::vector<Plane> planes;
  Eigen::Vector3d hopper_lo, hopper_hi;  // the hopper's inside (the insertion region's box)
  double sensor_z = 0;                   // the counting plane
  double fall_time = 0;                  // s from the tongue's end at rest to the sensor, free fall from rest
};
MeterGeometry meter_geometry(const MeterConfig& c, double seed_reach, double insert_top);
// The plate's angle profile for oscillations starting at t0 (0 at rest, -angle at the bottom).
std::vector<std::pair<double, double>> plate_angle_profile(const MeterConfig& c, double t0);

// What both engines derive from a config and a clump before a run: the size classes, the seed's
// reach (its largest bounding radius), the insertion region's top, the walls, the time step.
// Throws clumpkit::Error when the device cannot hold or pass the seeds.
struct MeterPlan {
  std::vector<double> scales;
  double reach = 0, insert_top = 0;  // m
  MeterGeometry geometry;
  double time_step = 0;              // s
  double fall_time = 0;              // s from the insertion region's top to the plate, free fall
};
MeterPlan plan_meter(const MeterConfig& c, const shape::Clump& clump);

struct MeterResult {
  std::vector<int> counts;          // seeds per oscillation
  std::vector<double> masses;       // kg per oscillation
  double mean = 0, variance = 0;    // of the counts (variance with n - 1)
  double flow_g_per_min = 0;        // counted mass / (oscillations x period)
  double seeding_kg_per_ha = 0;     // flow / (working_speed x row_spacing)
  int leaked_during_fill = 0;       // seeds that passed the sensor before the first oscillation's window
  int passed = 0;                   // every seed that passed the sensor (the counted, the leaked, the late)
  // Seeds cut: pressed into a wall beyond the overlap limit (the plate closing a hole on them);
  // they leave the world uncounted. Per oscillation by the stroke that cut them.
  std::vector<int> cut_counts;
  int cut = 0, cut_during_fill = 0;
  int seeds = 0, spheres = 0;       // inserted
  int left_in_hopper = 0;           // at the end, behind the front wall
  int outside = 0;                  // at the end, in front of it (on the tongue, falling) and not yet past the sensor
  double oscillation_start = 0;     // s, the fill's end
  double window_phase = 0;          // s after each stroke's start where its counting window begins (the quietest phase)
  double simulated_seconds = 0, wall_seconds = 0, time_step = 0;
  long sphere_steps = 0;
  std::vector<std::string> notes;
};

struct MeterProgress {
  std::string phase;  // "fill", "oscillation K"
  double time = 0, expected = 0, wall_seconds = 0;
  int counted = 0;
};

struct MeterControl {
  std::filesystem::path dir;  // frames, crossings.csv; empty: no files
  std::function<void(const MeterProgress&)> progress;
};

// Throws clumpkit::Error before any step when the device cannot hold or pass the seeds (a hole
// narrower than a seed, a hopper that cannot take them), or at a blow-up (a non-finite state, two
// seeds overlapping beyond the limit). A seed pressed into a wall beyond it is cut (MeterResult::cut).
MeterResult run_meter(const MeterConfig& c, const shape::Clump& clump, const MeterControl& control = {});

// What a run saw, on either engine: the tally's input.
struct MeterRecord {
  double start = -1;                  // s: the oscillations' start (the fill's end)
  std::vector<CountEvent> crossings;  // the sensor's, in time order, each seed once
  std::vector<double> masses;         // kg: the seed of each crossing
  std::vector<double> cut_times;      // s: one per seed cut
  double cut_limit = 0;               // the overlap (a fraction of a radius) beyond which a seed was cut
};
// The counting windows (from the quietest phase of the period), the counts and masses per
// oscillation, mean, variance, flow and seeding rate, the cut seeds per oscillation, and the
// notes on seeds leaked or cut: r's counting fields from the record.
void tally_meter(const MeterConfig& c, const MeterRecord& record, MeterResult& r);

// result.json of one meter run, and the counts per oscillation as CSV (oscillation,count,mass_g).
std::string meter_result_json(const MeterResult& r, const MeterConfig& c);
std::string meter_counts_csv(const MeterResult& r);
// meter.json read back (a finished run reused by a sweep); throws clumpkit::Error naming the file.
MeterResult read_meter_result(const std::filesystem::path& path);

}  // namespace clumpkit::dem
