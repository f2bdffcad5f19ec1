#pragma once
// Time-step estimates for a world (shared dem-force-laws.md): Rayleigh on the smallest sphere,
// T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766), and the Hertz contact time at a given speed.
#include "clumpkit/dem/engine/world.hpp"

namespace clumpkit::dem {

struct TimeStepEstimate {
  double rayleigh = 0;      // s, smallest over the spheres
  double hertz = 0;         // s, shortest Hertz contact time at the given impact speed
  double critical() const { return std::min(rayleigh, hertz); }
};

// impact_speed: the largest relative speed expected (m/s).
TimeStepEstimate estimate_time_step(const World& w, double impact_speed);

// The overlap (over the sphere's radius) beyond which a run counts as blown up, for bodies of
// `body_mass` whose smallest sphere (`r_min`, material `seed`) may land on a rigid wall at up to
// `impact_speed`: 1.5 x Hertz's largest overlap of that sphere carrying its whole body, and never
// below `floor`. A soft seed landing fast overlaps by a fifth of its radius in a sound run (the
// physics is then rough, and the run says so); a time step too long for the contact overlaps far
// beyond Hertz's estimate.
double overlap_limit(double floor, double body_mass, double r_min, const ElasticProperties& seed, double impact_speed);

// Throws clumpkit::Error when dt exceeds `max_fraction` of the Rayleigh step, naming both and
// the fix, unless `force` is set.
void check_time_step(const World& w, double dt, double max_fraction, double impact_speed, bool force);

}  // namespace clumpkit::dem
