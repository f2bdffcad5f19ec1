#pragma once
// Counters: a plane or a box that counts the bodies crossing into it, each body once, by its id
// (a seed meter's sensor below the exit holes; a hopper's outlet). A body is counted at the first
// step its centre of mass is behind the plane (against its normal) or inside the box after it was
// seen in front of it or outside; a body first seen behind or inside is never counted (it started
// there). Checked every step, so no crossing is missed at any output interval.
#include "clumpkit/dem/engine/world.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace clumpkit::dem {

struct Counter {
  std::string name;
  bool box = false;
  Eigen::Vector3d point = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::UnitZ();  // plane
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();          // box
  bool crossed(const Eigen::Vector3d& x) const {
    if (box) return (x.array() >= lo.array()).all() && (x.array() <= hi.array()).all();
    return normal.dot(x - point) < 0;
  }
};

struct CountEvent {
  double time = 0;
  int counter = 0;
  std::uint64_t body = 0;  // Body::id
};

// What the counters have seen, per counter and body id: 0 not yet seen, 1 seen in front or
// outside, 2 counted, 3 started behind or inside. Part of a run's checkpoint.
struct CounterState {
  std::vector<std::vector<std::uint8_t>> seen;
  std::vector<CountEvent> events;  // in time order
  std::vector<long> totals() const;
};

// Looks at every body once and records the new crossings at w.time.
void update_counters(const World& w, const std::vector<Counter>& counters, CounterState& state);

// series.csv columns: count_NAME (the bodies counted so far) per counter.
std::string counter_header(const std::vector<Counter>& counters);
std::string counter_row(const CounterState& state, std::size_t counters);
// counts.csv: time_s,counter,body_id, one row per crossing.
std::string count_events_csv(const std::vector<Counter>& counters, const CounterState& state);

}  // namespace clumpkit::dem
