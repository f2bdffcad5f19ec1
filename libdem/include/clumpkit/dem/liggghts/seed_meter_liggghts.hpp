#pragma once
// The seed meter as a LIGGGHTS 3.8 deck (the path for the paper's full case, 11,947 seeds of 28
// spheres, which outgrows one machine): the same plan as the native run (plan_meter: size
// classes, walls, insertion region, time step), the clump as multisphere templates with our
// exact mass and inertia, the plate and the front wall as STL meshes, the side and back walls as
// primitives; the fill settled until the rms speed falls below rest_speed; the plate swung by
// move/mesh rotate/variable with the angular rate of plate_angle_profile; the seeds below the
// sensor dumped every millisecond and deleted below it. The dumps are read back into the same
// tally as a native run's crossings (tally_meter).
#include "clumpkit/dem/liggghts/piling_liggghts.hpp"
#include "clumpkit/dem/meter/seed_meter.hpp"

namespace clumpkit::dem {

// Writes in.meter and its files (plate.stl, front_wall.stl, clump.multisphere) into o.dir.
void write_meter_deck(const MeterConfig& c, const shape::Clump& clump, const LiggghtsOptions& o);

// Writes, runs `mpirun -np K liggghts -in in.meter` and tallies the crossings. Throws
// clumpkit::Error when LIGGGHTS or mpirun is missing (before writing anything) or the run fails.
// crossings.csv into control.dir when it is given (the progress is not called: LIGGGHTS has its log).
MeterResult run_meter_liggghts(const MeterConfig& c, const shape::Clump& clump, const LiggghtsOptions& o, const MeterControl& control = {});

// The crossings of a LIGGGHTS dump of the spheres near and below the sensor (id id_multisphere
// z radius, frames at their time steps): each body once, at the first frame in which all of its
// `spheres` are there and their r^3-weighted centre is below sensor_z; its mass from its size
// (clump mass x the sum of r^3 over the template's).
struct DumpCrossings {
  std::vector<CountEvent> events;
  std::vector<double> masses;
};
DumpCrossings read_dump_crossings(const std::filesystem::path& dump, const shape::Clump& clump, double sensor_z, double time_step);

}  // namespace clumpkit::dem
