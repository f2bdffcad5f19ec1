#pragma once
// The piling test's read-out, the same for every engine: from the spheres of a final state,
// the surface profiles over the plates and over the floor, the four slope fits (internal: both
// plates; external: both flanks of the pile below), their standard errors, and how much the
// angles move with the bin width and the height band (the sensitivity block).
#include "clumpkit/dem/piling/piling.hpp"
#include "clumpkit/dem/piling/repose.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace clumpkit::dem {

// Both angles from the resting spheres (x, y, z, r) with bins of c.bin_diameters x d_eq and the
// band c.band_trim; the sides without an angle get a note saying why.
void measure_repose(const PilingConfig& c, const std::vector<Eigen::Vector4d>& spheres, double d_eq, ReposeResult& r);

// Both angles for bins of 0.5, 1 and 2 d_eq and bands 0.15-0.85, 0.2-0.8, 0.25-0.75.
std::vector<ReadoutVariant> repose_sensitivity(const PilingConfig& c, const std::vector<Eigen::Vector4d>& spheres, double d_eq);

// The whole read-out of a final state: the seeds moving faster than c.moving_speed left out
// (counted in r.moving_seeds), both angles, the sensitivity block, the spheres for the picture.
void read_out(const PilingConfig& c, const std::vector<SeedSphere>& state, double d_eq, ReposeResult& r);

// A final state written by any engine: a VTK XML PolyData or UnstructuredGrid file in any data
// mode VTK writes (a clumpkit frame, or one re-saved by ParaView: Points, radius, body_id and
// optionally velocity point arrays) or a LIGGGHTS/LAMMPS text dump whose ATOMS columns include x y z radius and
// a body column (mol, or id_multisphere), optionally vx vy vz; the last snapshot is read.
// Throws clumpkit::Error naming the file and what is missing.
std::vector<SeedSphere> read_final_state(const std::filesystem::path& path);

// Throws clumpkit::Error, naming `what` (the file) and the fix, when the state cannot be a
// drained pile of this box: seeds outside the box, seeds that fill only a part of it (a smaller
// box's pile, or the preset and scale not the pile's), seeds above the strike-off level (a state
// of the fill, before the panels opened), or no seed on either plate (a pour: no internal slope).
void check_state_is_a_pile_of(const PilingConfig& c, const std::vector<SeedSphere>& state, const std::string& what);

// The equivalent-volume diameter of the seeds in a state: the median of the exact union
// volumes of up to 25 of its seeds (for states without their clump file).
double state_equivalent_diameter(const std::vector<SeedSphere>& state);

std::string repose_json(const ReposeResult& r, const PilingConfig& c);
// Reads back what repose_json wrote (the angles and fits, the charge, the costs, the notes,
// the fingerprint; not the profiles or spheres). Throws clumpkit::Error naming the file.
ReposeResult repose_from_json(const std::filesystem::path& path);
// A side view through the glass: the resting spheres, both surface profiles, the fitted bins
// and lines with their angles, the box and the plates.
std::string repose_svg(const ReposeResult& r, const PilingConfig& c);

}  // namespace clumpkit::dem
