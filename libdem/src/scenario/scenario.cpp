// A scenario run: steps, rain, counters, the series, frames and checkpoints, and the blow-up
// checks (load_scenario reads the file: scenario_load.cpp).
#include "clumpkit/dem/scenario/scenario.hpp"

#include "clumpkit/atomic_file.hpp"
#include "clumpkit/dem/engine/checkpoint.hpp"
#include "clumpkit/dem/engine/insertion.hpp"
#include "clumpkit/dem/engine/output.hpp"
#include "clumpkit/dem/engine/step.hpp"
#include "clumpkit/dem/engine/time_step.hpp"
#include "clumpkit/dem/engine/world_measures.hpp"
#include "clumpkit/error.hpp"
#include "scenario/scenario_speed.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <fstream>

namespace clumpkit::dem {

namespace {

// The time series of an interrupted run, up to the checkpoint's time: rows written after it (a
// kill between the series and checkpoint renames) are dropped, as the resumed run writes them
// again. A missing series, or one with another header, cannot be continued.
std::string resumed_series(const std::filesystem::path& path, const std::string& header, double until) {
  std::ifstream in(path);
  if (!in)
    throw Error(fmt::format("cannot resume: '{}' is missing, so the run's time series cannot be continued; rerun from "
                            "the start", path.string()));
  std::string line, out;
  if (!std::getline(in, line) || line + "\n" != header)
    throw Error(fmt::format("cannot resume: '{}' does not start with this scenario's header; rerun from the start",
                            path.string()));
  out = header;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    double t = 0;
    try {
      t = std::stod(line);
    } catch (const std::exception&) {
      throw Error(fmt::format("cannot resume: '{}' has a row that does not start with a time; rerun from the start",
                              path.string()));
    }
    if (t > until) break;
    out += line + "\n";
  }
  return out;
}

// series.csv: the world's columns, then one count_NAME per counter.
std::string series_header(const World& w, const std::vector<Counter>& counters) {
  std::string h = time_series_header(w);
  if (counters.empty()) return h;
  h.pop_back();
  return h + counter_header(counters) + "\n";
}

std::string series_row(const World& w, const std::vector<Counter>& counters, const CounterState& state) {
  std::string row = time_series_row(w);
  if (counters.empty()) return row;
  row.pop_back();
  return row + counter_row(state, counters.size()) + "\n";
}

// Refused before any work: a body that starts behind a plane wall, or into it by more than the
// overlap a run allows, would be thrown out by the first contact force (the blow-up message
// would then blame the time step).
void check_bodies_clear_of_planes(const World& w, double max_overlap) {
  for (std::size_t k = 0; k < w.spheres.size(); ++k) {
    const Sphere& sp = w.spheres[k];
    const Body& b = w.bodies[static_cast<std::size_t>(sp.body)];
    const Eigen::Vector3d c = b.x + b.q * sp.offset;
    for (std::size_t p = 0; p < w.planes.size(); ++p) {
      const Plane& pl = w.planes[p];
      const double d = pl.normal.normalized().dot(c - pl.point);  // signed distance, + on the bodies' side
      if (sp.radius - d > max_overlap * sp.radius)
        throw Error(fmt::format(
            "body {} starts {} plane wall {} (point ({:g}, {:g}, {:g}) m, normal ({:g}, {:g}, {:g})): its sphere's centre is "
            "{:.3g} m {} the plane, radius {:.3g} m; bodies live on the side the normal points to: move the body or the "
            "wall, or turn the normal",
            sp.body, d < 0 ? "behind" : "into", p, pl.point.x(), pl.point.y(), pl.point.z(), pl.normal.x(),
            pl.normal.y(), pl.normal.z(), std::abs(d), d < 0 ? "behind" : "in front of", sp.radius));
    }
  }
}

// Refused before any work: a run no machine finishes (a huge duration, or a tiny time step).
void check_run_length(const World& w, double end) {
  constexpr double max_steps = 1e10;
  const double steps = (end - w.time) / w.dt;
  if (!(steps <= max_steps))
    throw Error(fmt::format("the run would take {:.3g} steps (simulation.duration {:g} s at dt {:.3g} s), more than {:.0e}; "
                            "shorten the duration or use larger bodies",
                            steps, end - w.time, w.dt, max_steps));
}

// Mechanical energy KE + m g h: it can only fall without driven walls or new bodies (contacts
// dissipate or store it), so a rise beyond 50 % of the reference is a blow-up.
double mechanical_energy(const World& w) {
  double e = kinetic_energy(w);
  for (const auto& b : w.bodies) e -= b.mass * w.gravity.dot(b.x);
  return e;
}

bool has_driven_walls(const World& w) {
  bool driven = false;
  for (const auto& m : w.meshes)
    driven = driven || m.motion.velocity.norm() > 0 || m.motion.angular_velocity != 0 ||
             !m.motion.velocity_profile.empty() || !m.motion.angle_profile.empty();
  return driven;
}

// Rain: each group's next batch when its time comes; true when bodies were added.
bool insert_due_batches(Scenario& s, RunCursor& cursor) {
  World& w = s.world;
  bool added = false;
  for (std::size_t g = 0; g < s.groups.size(); ++g) {
    InsertionGroup& grp = s.groups[g];
    int& done = cursor.batches_done[g];
    if (done < grp.batches && w.time >= done * grp.every - 0.5 * w.dt) {
      Insertion how = grp.how;
      how.seed += static_cast<std::uint64_t>(done);
      insert_bodies(w, grp.body, how);
      ++done;
      added = true;
    }
  }
  return added;
}

// The energy reference a blow-up is measured against, taken again when bodies are added.
struct EnergyReference {
  double e = 0, scale = 0;
  explicit EnergyReference(const World& w) : e(mechanical_energy(w)), scale(std::abs(e) + kinetic_energy(w) + 1e-30) {}
};

// Throws, after saving the series, when the state is not finite, an overlap passes the
// scenario's limit or the energy of an undriven scene grew.
void check_not_blown_up(const Scenario& s, const EnergyReference& ref, bool driven, long steps, const std::filesystem::path& dir,
                        const std::string& series) {
  const World& w = s.world;
  bool finite = true;
  for (const auto& b : w.bodies) finite = finite && b.x.allFinite() && b.v.allFinite() && b.L.allFinite();
  const double e_now = finite && !driven ? mechanical_energy(w) : ref.e;
  const bool grew = e_now > ref.e + 0.5 * ref.scale;
  if (finite && !(w.max_overlap_ratio > s.max_overlap) && !grew) return;
  write_file_atomically(dir / "series.csv", series);
  const std::string cause = speed_cause(w, {s.expected_speed, s.expected_speed_source}, s.max_overlap);
  throw Error(fmt::format("blow-up at t = {:.6g} s (step {}): {}; the series so far is in {} and the last good "
                          "state in {}; {}",
                          w.time, steps,
                          !finite ? std::string("a body's state is not finite")
                          : grew  ? fmt::format("the mechanical energy grew from {:.4g} J to {:.4g} J", ref.e, e_now)
                                  : fmt::format("overlap {:.1f} % of a radius exceeds simulation.max_overlap {:.1f} %",
                                                100 * w.max_overlap_ratio, 100 * s.max_overlap),
                          (dir / "series.csv").string(), (dir / "checkpoint.bin").string(),
                          cause.empty() ? "reduce the time step (simulation.time_step_fraction) or stiffen the materials" : cause));
}

}  // namespace

RunSummary run_scenario(Scenario& s, const std::filesystem::path& dir,
                        const std::function<void(const RunProgress&)>& progress, const RunControl& control) {
  World& w = s.world;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!std::filesystem::is_directory(dir)) throw Error("cannot create the output directory " + dir.string());
  const auto t0 = std::chrono::steady_clock::now();
  const auto checkpoint = dir / "checkpoint.bin";
  RunCursor cursor;
  cursor.batches_done.assign(s.groups.size(), 1);  // the first batch of every group is placed by load_scenario
  std::string series;
  if (control.resume) {
    read_checkpoint(checkpoint, w, cursor, s.identity, s.duration);
    series = resumed_series(dir / "series.csv", series_header(w, s.counters), w.time + 0.5 * w.dt);
  } else {
    series = series_header(w, s.counters);
  }
  FrameSeries frames(dir, "frame", cursor.frame_times);
  RunSummary sum;
  const double end = control.until >= 0 ? std::min(control.until, s.duration) : s.duration;
  if (!control.resume) check_bodies_clear_of_planes(w, s.max_overlap);
  check_run_length(w, end);
  if (!w.forces_ready) compute_forces(w);
  const bool driven = has_driven_walls(w);
  EnergyReference ref(w);
  const auto save = [&] {
    cursor.frame_times = frames.times();
    // The series first: a kill between the two renames leaves rows past the checkpoint, which a
    // resume drops, never a checkpoint past the series.
    write_file_atomically(dir / "series.csv", series);
    if (!s.counters.empty()) write_file_atomically(dir / "counts.csv", count_events_csv(s.counters, cursor.counters));
    write_checkpoint(checkpoint, w, cursor, s.identity);
  };
  if (!s.counters.empty() && !control.resume) update_counters(w, s.counters, cursor.counters);
  while (true) {
    if (w.time >= cursor.next_output - 0.5 * w.dt) {
      series += series_row(w, s.counters, cursor.counters);
      if (s.output.frames) frames.write(w);
      cursor.next_output += s.output.every;
      save();
      if (progress)
        progress({w.time, s.duration, kinetic_energy(w),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()});
    }
    if (w.time >= end - 0.5 * w.dt) break;
    if (insert_due_batches(s, cursor)) ref = EnergyReference(w);
    step(w);
    ++sum.steps;
    if (!s.counters.empty()) update_counters(w, s.counters, cursor.counters);
    check_not_blown_up(s, ref, driven, sum.steps, dir, series);
  }
  save();
  sum.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  sum.final_kinetic_energy = kinetic_energy(w);
  sum.frames = frames.frames();
  return sum;
}

}  // namespace clumpkit::dem
