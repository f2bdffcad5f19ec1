// The step rate of a real pile where it stands: a copy of a pile's directory (pile.toml and
// checkpoint.bin, as `clumpkit pile` leaves them) resumed on THREADS threads, run WARMUP_MS
// simulated milliseconds untimed (reading the checkpoint, the first list build, the first
// reordering of the bodies by place, every 1,000 steps), then timed for SIM_MS. The copy in
// PILE_DIR is used as scratch (its checkpoint may be rewritten); keep the original elsewhere.
// Usage: bench_pile_rate CLUMP.json PILE_DIR THREADS WARMUP_MS SIM_MS
#include "clumpkit/dem/piling/piling.hpp"
#include "clumpkit/shape/clump_file.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <exception>
#include <string>

using namespace clumpkit;
using Clock = std::chrono::steady_clock;

namespace {
struct Enough : std::exception {};
}  // namespace

int main(int argc, char** argv) {
  if (argc != 6) {
    fmt::print(stderr, "usage: bench_pile_rate CLUMP.json PILE_DIR THREADS WARMUP_MS SIM_MS\n");
    return 2;
  }
  const shape::ClumpDocument doc = shape::read_clump_file(argv[1]);
  const std::filesystem::path dir = argv[2];
  dem::PilingConfig c = dem::load_piling_config(dir / "pile.toml", dem::piling_preset("study", "preset"));
  c.threads = std::atoi(argv[3]);
  const double warmup = std::atof(argv[4]) * 1e-3, span = std::atof(argv[5]) * 1e-3;
  double first = -1, t0 = -1, t1 = 0, wall = 0;
  Clock::time_point start;
  dem::PilingControl control;
  control.dir = dir;
  control.frames = false;
  control.resume = true;
  control.progress = [&](const dem::PilingProgress& p) {
    if (first < 0) first = p.time;
    if (t0 < 0) {
      if (p.time >= first + warmup - 1e-9) t0 = p.time, start = Clock::now();
      return;
    }
    if (p.time < t0 + span - 1e-9) return;
    t1 = p.time, wall = std::chrono::duration<double>(Clock::now() - start).count();
    throw Enough{};
  };
  try {
    dem::run_piling(c, doc.clump, control);
    fmt::print(stderr, "the pile ended before {} ms had passed\n", span * 1e3);
    return 1;
  } catch (const Enough&) {
  }
  const double steps = (t1 - t0) / dem::plan_piling(c, doc.clump).time_step;
  fmt::print("{} threads: t {:.4f} -> {:.4f} s ({:.0f} steps) in {:.2f} s wall: {:.1f} steps/s, {:.2f} ms a step\n", c.threads, t0, t1,
             steps, wall, steps / wall, 1e3 * wall / steps);
  return 0;
}
