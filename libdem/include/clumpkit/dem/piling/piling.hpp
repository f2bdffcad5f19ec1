#pragma once
// The paper's piling test (sesame-dem-paper.txt, "Piling tests"): a glass box L x H x W inside
// (200 x 200 x 34 mm), split at mid height; the upper compartment's floor is two fixed steel
// plates at the sides and two movable steel panels in the middle, 0.6 mm below the plates. The
// upper compartment is filled (random insertion), settled and struck off flat at the fill
// height; the panels are pulled apart along x, the seeds drain into the lower compartment, and
// the run ends when the motion has died out. The internal (drained) angle is the slope left on
// both fixed plates, the external (poured) angle both flanks of the pile below.
#include "clumpkit/dem/engine/contact_laws.hpp"
#include "clumpkit/dem/piling/repose.hpp"
#include "clumpkit/shape/time_step_material.hpp"
#include "clumpkit/dem/engine/world.hpp"
#include "clumpkit/shape/clump.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace clumpkit::dem {

// How the drain ends: when the read-out has converged (both angles steady, almost no seed
// moving), or when the whole charge is at rest (the rms speed rule of the fill).
enum class DrainEnd { converged, rest };

// The test's fixed protocol: one place for the values both engines read (the native run and
// the LIGGGHTS deck writer).
struct PilingProtocol {
  static constexpr double gravity = 9.81;            // m/s^2
  static constexpr double glass_density = 2500;      // kg/m^3 (walls: informative, they do not move)
  static constexpr double steel_density = 7850;
  static constexpr double settle_window = 0.05;      // s the fill's rms speed must stay below rest_speed
  static constexpr double settle_min = 0.05;         // s after the fall before the fill may count as settled
  static constexpr double drain_min = 0.15;          // s after the panels stopped before the rest rule may end the drain
  static constexpr double insert_gap = 1e-4;         // m between the plates and the insertion region
  static constexpr double fill_fraction = 0.5;       // solid fraction the struck fill is planned for
  static constexpr double overlap_limit = 0.2;       // blow-up: an overlap beyond this fraction of a radius, or beyond 1.5 x Hertz's estimate for the landing (time_step.hpp)
  static constexpr int insertion_tries = 20000;      // random trials per seed
  static constexpr double rest_check_every = 1e-3;   // s of simulated time between the rest checks (native)
  static constexpr double deck_rest_check_every = 1e-2;  // s between the LIGGGHTS deck's checks (each a `run` of its own)
};

struct PilingConfig {
  // Box (m) at scale 1; `scale` multiplies every length of the box, never the seeds.
  double length = 0.200, height = 0.200, width = 0.034;
  double plate_width = 0.050;   // each fixed plate; the panels cover length - 2 plate_width
  double panel_gap = 0.6e-3;    // panels this far below the plates
  double panel_speed = 0.5;     // m/s, each panel pulled towards its side
  double fill_height = 0.026;   // strike-off level above the plates: the paper's 107 g at 603 kg/m^3
  double scale = 1;

  // Materials (SI): seed G, nu; glass and steel walls (dem-force-laws.md, starting set).
  double seed_shear_modulus = shape::TimeStepMaterial{}.shear_modulus;
  double seed_poisson = shape::TimeStepMaterial{}.poisson_ratio;
  double glass_shear_modulus = 2.7e10, glass_poisson = 0.23;
  double steel_shear_modulus = 7.9e10, steel_poisson = 0.3;
  Interaction seed_seed{.restitution = 0.45, .friction = 0.45, .rolling_friction = 0.04, .rolling_damping = 0.3};
  Interaction seed_glass{.restitution = 0.35, .friction = 0.32, .rolling_friction = 0.05, .rolling_damping = 0.3};
  Interaction seed_steel{.restitution = 0.35, .friction = 0.52, .rolling_friction = 0.05, .rolling_damping = 0.3};
  RollingModel rolling = RollingModel::cdt;
  double size_sd = 0.048;  // of the body scale: Table 1's L, W, T deviations combined, (1/3)|sd_rel|
  int size_classes = 5;    // equal-probability classes of that normal distribution, the same in both engines

  double time_step_fraction = 0.2;  // of the Rayleigh step of the smallest sphere
  double rest_speed = 0.01;         // m/s: the fill is settled when sqrt(2 KE / M) stays below it
  double max_time = 6;              // s of simulated time, a safety stop (said in the result)
  double fill_margin = 1.3;         // insert this times the bodies the struck fill needs
  double insert_fraction = 0.12;    // solid fraction of the insertion region (random trials jam above ~0.2)
  std::uint64_t seed = 1;           // insertion seed (repeats use others)
  double frame_every = 0.05;        // s between VTP frames and checkpoints
  int threads = 0;                  // 0: OpenMP's default

  // The read-out (docs/piling.md, "How the angles are measured").
  double bin_diameters = 0.5;   // profile bin width, in the seed's equivalent-volume diameters
  double band_trim = 0.2;       // fit the bins in [trim, 1 - trim] of the toe-to-crest height
  double moving_speed = 0.05;   // m/s: a seed faster than this is left out of the read-out, and counts as moving

  // The end of the drain.
  DrainEnd drain_end = DrainEnd::converged;
  double converge_angle = 0.5;    // degrees: both angles within this over converge_window ...
  double converge_window = 0.1;   // s of simulated time
  double moving_fraction = 0.01;  // ... and fewer than this fraction of the seeds moving
  double readout_every = 0.01;    // s between read-outs during the drain

  // Derived lengths at this scale.
  double L() const { return length * scale; }
  double H() const { return height * scale; }
  double W() const { return width * scale; }
  double plate() const { return plate_width * scale; }
  double divider() const { return 0.5 * H(); }  // height of the plates' top face
  double fill() const { return fill_height * scale; }
};

const char* drain_end_name(DrainEnd e);

// The scale factors of the size classes: the medians of size_classes equal-probability bins of
// the normal distribution N(1, size_sd) (libshape's size family, as `export --sizes`).
std::vector<double> size_class_scales(const PilingConfig& c);
std::vector<double> size_class_scales(double size_sd, int size_classes);

// Reads a TOML config (docs/piling.md); unknown keys and out-of-range values name the key.
// Keys not given keep the values of `base` (the paper's box and the starting set by default).
PilingConfig load_piling_config(const std::filesystem::path& path, const PilingConfig& base = {});
// The same from TOML text; errors name `origin` in place of a file.
PilingConfig parse_piling_config(const std::string& text, const std::string& origin, const PilingConfig& base = {});
// `base` with one number set by its key ("seed_seed.friction"), checked as the config file's
// reader checks it (unknown key, out of range: an error naming `origin` and the key).
PilingConfig with_piling_value(const PilingConfig& base, const std::string& key, double value, const std::string& origin);
// Sets c.scale, the box's scale: finite and in [0.001, 100], else clumpkit::Error naming `what`
// (the option or argument that gave it).
void set_box_scale(PilingConfig& c, double scale, const std::string& what);
// Every key of the config as TOML that load_piling_config reads back to the same config.
std::string piling_config_toml(const PilingConfig& c);

// The sphere-count study's default: the paper's box at the smallest scale whose piles hold a
// slope of at least 10 bins on every side (docs/piling.md, "What the scale does"), a softer
// seed (G 2.5 MPa, in the 1-20 MPa range of dem-force-laws.md) and 30 % of the Rayleigh step.
PilingConfig study_piling_config();
// A first look in minutes: the same at scale 0.2, too small to decide N (the study says so).
PilingConfig quick_piling_config();
// "paper" (PilingConfig{}: the full box, the starting set), "study" or "quick"; an unknown name
// is an error naming `what`.
PilingConfig piling_preset(const std::string& name, const std::string& what = "preset");

struct ReposeSide {
  SlopeFit left, right;
  double mean_deg() const;  // of the sides that fitted
  double se_deg() const;    // its standard error: 1/2 sqrt(se_l^2 + se_r^2), or the one side's
  int sides() const;        // sides that fitted (0, 1, 2)
};

// Both angles for one choice of bin width and height band (the sensitivity block).
struct ReadoutVariant {
  double bin_diameters = 0, trim = 0;
  double internal_deg = NAN, external_deg = NAN;
};

struct ReposeResult {
  ReposeSide internal, external;
  std::vector<ReadoutVariant> sensitivity;  // bins 0.5, 1, 2 d_eq x bands 0.15, 0.2, 0.25
  double equivalent_diameter = 0;  // m, of the seed: sets the bins
  int seeds_in_state = 0, moving_seeds = 0;  // in the final state; the moving ones were left out
  double bulk_density = 0;     // kg/m^3 of the struck fill
  double solid_fraction = 0;   // bulk density / particle density
  int particles = 0;           // in the struck fill (the test's charge)
  int spheres = 0;
  double simulated_seconds = 0, wall_seconds = 0, time_step = 0;
  double open_time = 0;        // s, when the panels started to move
  double max_overlap = 0;      // native: the largest overlap over a sphere's radius at the run's checks
  bool came_to_rest = false;   // false: stopped at max_time
  std::string drain_end;       // the rule that ended the drain ("converged", "rest", "max_time")
  struct DrainReadout {
    double time, internal_deg, external_deg, moving_fraction;
  };
  std::vector<DrainReadout> drain_readouts;  // native, drain_end converged: the read-outs since the panels stopped
  std::vector<SurfacePoint> upper_profile, lower_profile;  // for the picture
  std::vector<Eigen::Vector4d> final_spheres;              // resting spheres, for the picture
  std::vector<std::string> notes;
  std::string fingerprint;  // of the config and the clump the pile ran with (piling_fingerprint)
  bool failed = false;      // the pile stopped with an error (in notes); no angles
  bool pending = false;     // a LIGGGHTS deck written for another machine and not yet run there; no angles
};

// A hash (FNV-1a, 64 bits, hex) of every config value and the clump's spheres and density: two
// piles with the same fingerprint and engine are the same computation.
std::string piling_fingerprint(const PilingConfig& c, const shape::Clump& clump);

struct PilingProgress {
  std::string phase;  // "fill", "drain"
  double time = 0, expected = 0, rms_speed = 0, wall_seconds = 0;
};

struct PilingControl {
  std::filesystem::path dir;  // frames, checkpoint, result; empty: no files
  bool frames = true;
  bool resume = false;        // from dir/checkpoint.bin
  std::function<void(const PilingProgress&)> progress;
};

// The drain's end by the read-out (drain_end converged): both angles steady over the last
// converge_window (the means of its two halves within converge_angle) and fewer than
// moving_fraction of the seeds moving.
bool readout_converged(const PilingConfig& c, const std::vector<ReposeResult::DrainReadout>& history);

// The clump in its canonical frame with its effective density. Throws clumpkit::Error before
// any long work when the box cannot hold a pile of these seeds.
ReposeResult run_piling(const PilingConfig& c, const shape::Clump& clump, const PilingControl& control = {});

// Bodies the struck fill needs (bulk fraction 0.5) and the insertion region's top; checks the box.
struct PilingPlan {
  int bodies = 0;            // to insert
  double insert_top = 0;     // m
  double expected_time = 0;  // s of simulated time, for the ETA
  double time_step = 0;      // s: time_step_fraction of the Rayleigh step of the smallest sphere (smallest class)
};
PilingPlan plan_piling(const PilingConfig& c, const shape::Clump& clump);

// The sphere-steps a pile is planned to take (the seeds inserted x their spheres x the plan's
// steps) and the wall time they are expected to cost on `threads` threads (0: all cores), at the
// native engine's rate on the piling deck of a 2-core machine (bench/RESULTS.md). An estimate for
// planning, not a measurement: the drain may run longer than planned, and machines differ.
double planned_sphere_steps(const PilingPlan& plan, const shape::Clump& clump);
double estimated_pile_seconds(const PilingPlan& plan, const shape::Clump& clump, int threads);

// The seed's equivalent-volume diameter (6 V / pi)^(1/3), V its union volume.
double equivalent_diameter(const shape::Clump& clump);

}  // namespace clumpkit::dem
