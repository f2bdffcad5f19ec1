#include "clumpkit/dem/pile.hpp"

#include "clumpkit/atomic_file.hpp"
#include "clumpkit/dem/piling_liggghts.hpp"
#include "clumpkit/dem/piling_readout.hpp"
#include "clumpkit/error.hpp"

#include <fmt/format.h>

namespace clumpkit::dem {

const char* piling_engine_name(PilingEngine e) { return e == PilingEngine::native ? "native" : "liggghts"; }

PilingEngine parse_piling_engine(const std::string& name, const std::string& what) {
  if (name == "native") return PilingEngine::native;
  if (name == "liggghts") return PilingEngine::liggghts;
  throw Error(fmt::format("{} '{}' is unknown; use native or liggghts", what, name));
}

void check_piling_engine(PilingEngine e, int processes) {
  if (processes < 1) throw Error(fmt::format("the number of MPI processes must be at least 1 (got {})", processes));
  if (e == PilingEngine::liggghts) require_liggghts();
}

std::string pile_fingerprint(const PilingConfig& c, const shape::Clump& clump, PilingEngine e) {
  return piling_fingerprint(c, clump) + "-" + piling_engine_name(e);
}

ReposeResult run_pile(const PilingConfig& c, const shape::Clump& clump, const PileRequest& request) {
  check_piling_engine(request.engine, request.processes);
  ReposeResult r;
  if (request.engine == PilingEngine::liggghts) {
    LiggghtsOptions o;
    o.dir = request.dir / "liggghts";
    o.processes = request.processes;
    r = run_piling_liggghts(c, clump, o);
  } else {
    PilingControl control;
    control.dir = request.dir;
    control.resume = request.resume;
    control.frames = request.frames;
    control.progress = request.progress;
    r = run_piling(c, clump, control);
  }
  r.fingerprint = pile_fingerprint(c, clump, request.engine);
  write_file_atomically(request.dir / "result.json", repose_json(r, c));
  write_file_atomically(request.dir / "profile.svg", repose_svg(r, c));
  return r;
}

std::optional<ReposeResult> finished_pile(const PilingConfig& c, const shape::Clump& clump, const PileRequest& request) {
  const auto path = request.dir / "result.json";
  if (!std::filesystem::exists(path)) return std::nullopt;
  ReposeResult r = repose_from_json(path);
  if (r.failed || r.fingerprint != pile_fingerprint(c, clump, request.engine)) return std::nullopt;
  return r;
}

}  // namespace clumpkit::dem
