#pragma once
// What every clumpkit LIGGGHTS 3.8 deck shares (the piling test's, the seed meter's): the seeds'
// size classes as multisphere templates with our exact mass and inertia, the insertion's primes
// from the config's seed, the materials and the contact model per atom type, STL walls, the rest
// check's loop, and running the deck under mpirun.
#include "clumpkit/dem/engine/contact_laws.hpp"
#include "clumpkit/dem/liggghts/piling_liggghts.hpp"
#include "clumpkit/dem/engine/world.hpp"
#include "clumpkit/shape/clump.hpp"

#include <Eigen/Dense>

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace clumpkit::dem::deck {

// The template fixes pts1..ptsK of the size classes (seed.size_classes <= 8), each of weight 1/K,
// and the distribution pdd1 over them, seeded from `seed` (distinct primes > 10000 per seed, so
// repeats with other seeds are other runs). `insertion_seed` is the prime left for the insertion.
struct SizeClasses {
  std::string lines;
  long insertion_seed = 0;
};
SizeClasses size_classes(const shape::Clump& clump, const std::vector<double>& scales, std::uint64_t seed);

// The materials of atom types 1 (the seed) .. n, and the pair_style: `seed_with[k]` is the seed's
// interaction with type k + 1 (k = 0 the seed itself); pairs of two wall types never touch (the
// seed's own values stand there). The model string is what wall/gran fixes repeat.
struct ContactModel {
  std::string lines;
  std::string model;  // "model hertz tangential history [rolling_friction cdt|epsd]"
};
ContactModel contact_model(const std::vector<ElasticProperties>& types, const std::vector<Interaction>& seed_with, RollingModel rolling);

// clump.multisphere, the spheres the templates read: x y z r per line, the clump's principal frame.
std::string multisphere_file(const shape::Clump& clump);

// An ASCII STL of the triangles (m, as the deck's SI units).
std::string stl(const std::string& name, const std::vector<Eigen::Vector3d>& v, const std::vector<std::array<int, 3>>& t);

// `run check` steps at a time from `label` until the rms speed v_vrms falls below rest_speed or
// the step reaches max_steps (v_vrms and v_st as the thermo block defines them).
std::string rest_loop(const std::string& label, long check, double rest_speed, long max_steps);
// The thermo block the rest loops read: v_vrms = sqrt(2 KE / M), v_st = step, every `check` steps.
std::string rest_thermo(double time_step, long check);

// The thermo lines of a deck's log (step atoms ke v_vrms ...): the last step and rms speed, and
// the sphere-steps run (atoms x steps, summed between the lines).
struct ThermoTail {
  long last_step = 0;
  double last_vrms = 0;
  long sphere_steps = 0;
};
ThermoTail read_thermo_tail(const std::filesystem::path& log);

// Runs `mpirun -np K liggghts -in INPUT` in o.dir; throws clumpkit::Error naming the log when it fails.
void run_deck(const LiggghtsOptions& o, const std::string& input);

}  // namespace clumpkit::dem::deck
