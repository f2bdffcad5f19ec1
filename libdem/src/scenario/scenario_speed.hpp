#pragma once
// The fastest a scenario's bodies are expected to meet each other or a wall, from the scenario's
// own numbers, and what a blow-up at that speed is caused by (a speed the time step was not chosen
// for, or one at which Hertz theory itself overlaps beyond the run's limit), so that a blow-up is
// blamed on its cause rather than always on the time step.
#include "clumpkit/dem/scenario/scenario.hpp"

#include <string>
#include <vector>

namespace clumpkit::dem {

struct SpeedScale {
  double speed = 0;    // m/s
  std::string source;  // what sets it ("the velocity of bodies[0]", "a fall of 0.06 m under gravity 9.81 m/s^2")
};

// The largest of: the bodies' starting speeds, each group's insertion velocity, each mesh wall's
// speed (translation plus rotation at its furthest vertex, profiles included) and a free fall
// sqrt(2 |g| H) over the scene's height H along gravity (bodies, insertion regions, walls).
SpeedScale scenario_speed(const World& w, const std::vector<InsertionGroup>& groups);

// Why the scenario can blow up at speed `v` with time step w.dt: Hertz's own largest overlap of
// the smallest sphere beyond `max_overlap`, or a contact resolved in fewer than 10 steps; "" when
// the speed explains neither.
std::string speed_cause(const World& w, const SpeedScale& v, double max_overlap);

}  // namespace clumpkit::dem
