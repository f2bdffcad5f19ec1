#pragma once
// The piling test as a LIGGGHTS 3.8 deck (the path for runs that outgrow one machine): the
// clump as multisphere templates with our exact mass and inertia (five size classes for the
// normal size distribution), the glass walls as primitives, the plates and panels as STL
// meshes, the same insertion region and count, the fill settled until the rms speed falls
// below rest_speed, struck off with delete_atoms (a body goes when any sphere is above the
// level, as in our engine), the panels pulled with move/mesh, the drain run until rest; then
// the dumps are read back and measured with the same code as our runs.
#include "clumpkit/dem/piling/piling.hpp"

#include <filesystem>
#include <string>

namespace clumpkit::dem {

struct LiggghtsOptions {
  std::filesystem::path dir;   // deck, templates, meshes, dumps and log: kept for a cluster
  int processes = 1;           // mpirun -np
  std::string executable = "liggghts";
};

// The `fix ID all particletemplate/multisphere` line (newline-terminated) of the clump scaled by
// `scale`: spheres from `spheres_file` (x y z r in the clump's principal frame), our exact mass
// and principal inertia (use_density keeps them), atom type `type`, seed a prime > 10000.
std::string liggghts_template_fix(const std::string& id, long seed, const shape::Clump& clump, double scale, int type,
                                  const std::string& spheres_file = "clump.multisphere");

// Throws clumpkit::Error naming the package when `executable` or mpirun is not on the PATH.
void require_liggghts(const std::string& executable = "liggghts");
// Throws clumpkit::Error when `processes` (mpirun -np) is below 1.
void check_mpi_processes(int processes);

// Writes the deck and its files into o.dir without running it.
void write_piling_deck(const PilingConfig& c, const shape::Clump& clump, const LiggghtsOptions& o);

// Measures a deck that has run in o.dir (its fill.dump, final.dump and log.liggghts), here or on
// another machine: what run_piling_liggghts does after its run (wall_seconds 0). Throws
// clumpkit::Error naming what is missing.
ReposeResult read_piling_liggghts(const PilingConfig& c, const shape::Clump& clump, const LiggghtsOptions& o);

// Writes, runs `mpirun -np K liggghts -in in.piling` and measures. Throws clumpkit::Error when
// LIGGGHTS or mpirun is missing (before writing anything) or the run fails (naming its log).
ReposeResult run_piling_liggghts(const PilingConfig& c, const shape::Clump& clump, const LiggghtsOptions& o);

}  // namespace clumpkit::dem
