#pragma once
// The paper's piling test (sesame-dem-paper.txt, "Piling tests"): a glass box L x H x W inside
// (200 x 200 x 34 mm), split at mid height; the upper compartment's floor is two fixed steel
// plates at the sides and two movable steel panels in the middle, 0.6 mm below the plates. The
// upper compartment is filled (random insertion), settled and struck off flat at the fill
// height; the panels are pulled apart along x, the seeds drain into the lower compartment, and
// the run ends when the motion has died out. The internal (drained) angle is the slope left on
// both fixed plates, the external (poured) angle both flanks of the pile below.
#include "clumpkit/dem/contact_laws.hpp"
#include "clumpkit/dem/repose.hpp"
#include "clumpkit/dem/world.hpp"
#include "clumpkit/shape/clump.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace clumpkit::dem {

struct PilingConfig {
  // Box (m) at scale 1; `scale` multiplies every length of the box, never the seeds.
  double length = 0.200, height = 0.200, width = 0.034;
  double plate_width = 0.050;   // each fixed plate; the panels cover length - 2 plate_width
  double panel_gap = 0.6e-3;    // panels this far below the plates
  double panel_speed = 0.5;     // m/s, each panel pulled towards its side
  double fill_height = 0.026;   // strike-off level above the plates: the paper's 107 g at 603 kg/m^3
  double scale = 1;

  // Materials (SI): seed G, nu; glass and steel walls (dem-force-laws.md, starting set).
  double seed_shear_modulus = 1e7, seed_poisson = 0.3;
  double glass_shear_modulus = 2.7e10, glass_poisson = 0.23;
  double steel_shear_modulus = 7.9e10, steel_poisson = 0.3;
  Interaction seed_seed{0.45, 0.45, 0.04, 0.3};
  Interaction seed_glass{0.35, 0.32, 0.05, 0.3};
  Interaction seed_steel{0.35, 0.52, 0.05, 0.3};
  RollingModel rolling = RollingModel::cdt;
  double size_sd = 0.048;  // of the body scale: Table 1's L, W, T deviations combined, (1/3)|sd_rel|

  double time_step_fraction = 0.2;  // of the Rayleigh step of the smallest sphere
  double rest_speed = 0.01;         // m/s: the run ends when sqrt(2 KE / M) falls below it
  double max_time = 6;              // s of simulated time, a safety stop (said in the result)
  double fill_margin = 1.3;         // insert this times the bodies the struck fill needs
  std::uint64_t seed = 1;           // insertion seed (repeats use others)
  double frame_every = 0.05;        // s between VTP frames and checkpoints
  int threads = 0;                  // 0: OpenMP's default

  // Derived lengths at this scale.
  double L() const { return length * scale; }
  double H() const { return height * scale; }
  double W() const { return width * scale; }
  double plate() const { return plate_width * scale; }
  double divider() const { return 0.5 * H(); }  // height of the plates' top face
  double fill() const { return fill_height * scale; }
};

// Reads a TOML config (docs/piling.md); unknown keys and out-of-range values name the key.
PilingConfig load_piling_config(const std::filesystem::path& path);

struct ReposeSide {
  SlopeFit left, right;
  double mean_deg() const;  // of the sides that fitted
};

struct ReposeResult {
  ReposeSide internal, external;
  double bulk_density = 0;     // kg/m^3 of the struck fill
  double solid_fraction = 0;   // bulk density / particle density
  int particles = 0;           // in the struck fill (the test's charge)
  int spheres = 0;
  double simulated_seconds = 0, wall_seconds = 0, time_step = 0;
  double open_time = 0;        // s, when the panels started to move
  bool came_to_rest = false;   // false: stopped at max_time
  std::vector<SurfacePoint> upper_profile, lower_profile;  // for the picture
  std::vector<std::string> notes;
};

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

// The clump in its canonical frame with its effective density. Throws clumpkit::Error before
// any long work when the box cannot hold a pile of these seeds.
ReposeResult run_piling(const PilingConfig& c, const shape::Clump& clump, const PilingControl& control = {});

// Bodies the struck fill needs (bulk fraction 0.6) and the insertion region's top; checks the box.
struct PilingPlan {
  int bodies = 0;            // to insert
  double insert_top = 0;     // m
  double expected_time = 0;  // s of simulated time, for the ETA
  double time_step = 0;      // s: time_step_fraction of the Rayleigh step of the smallest sphere (scale 1 - 3 sd)
};
PilingPlan plan_piling(const PilingConfig& c, const shape::Clump& clump);

// The surface profile's bin width: half the clump's equivalent-volume diameter (6 V / pi)^(1/3).
double profile_bin(const shape::Clump& clump);

// Measures both angles from sphere (x, y, z, r) rows; used for our runs and LIGGGHTS' dumps.
void measure_repose(const PilingConfig& c, const std::vector<Eigen::Vector4d>& spheres, double bin, ReposeResult& r);

std::string repose_json(const ReposeResult& r, const PilingConfig& c);
std::string repose_svg(const ReposeResult& r, const PilingConfig& c);  // profiles, fitted lines, the box

}  // namespace clumpkit::dem
