#include "pile_run.hpp"

#include "clumpkit/atomic_file.hpp"
#include "clumpkit/dem/piling_liggghts.hpp"
#include "clumpkit/error.hpp"

#include <fmt/format.h>

#include <iostream>

namespace clumpkit::cli {

void check_engine(const Engine& e) {
  if (e.name != "native" && e.name != "liggghts")
    throw Error(fmt::format("--engine '{}' is unknown; use native or liggghts", e.name));
  if (e.name == "liggghts") dem::require_liggghts();
  if (e.processes < 1) throw Error("--np must be at least 1");
}

dem::ReposeResult run_pile(const dem::PilingConfig& c, const shape::Clump& clump, const std::filesystem::path& dir,
                           bool resume, bool frames, bool progress, const Engine& engine) {
  if (engine.name == "liggghts") {
    dem::LiggghtsOptions o;
    o.dir = dir / "liggghts";
    o.processes = engine.processes;
    const dem::ReposeResult r = dem::run_piling_liggghts(c, clump, o);
    write_file_atomically(dir / "result.json", dem::repose_json(r, c));
    write_file_atomically(dir / "profile.svg", dem::repose_svg(r, c));
    return r;
  }
  dem::PilingControl control;
  control.dir = dir;
  control.resume = resume;
  control.frames = frames;
  if (progress)
    control.progress = [](const dem::PilingProgress& p) {
      const double eta = p.time > 0 ? p.wall_seconds * std::max(0.0, p.expected - p.time) / p.time : 0;
      std::cerr << fmt::format("\r  {:5s} t {:.3f} s of about {:.2f} s  rms speed {:.2e} m/s  ETA {:.0f} s   ", p.phase, p.time,
                               p.expected, p.rms_speed, eta)
                << std::flush;
    };
  const dem::ReposeResult r = dem::run_piling(c, clump, control);
  if (progress) std::cerr << "\n";
  write_file_atomically(dir / "result.json", dem::repose_json(r, c));
  write_file_atomically(dir / "profile.svg", dem::repose_svg(r, c));
  return r;
}

}  // namespace clumpkit::cli
