#include "clumpkit/dem/piling/pile.hpp"

#include "clumpkit/atomic_file.hpp"
#include "clumpkit/dem/liggghts/piling_liggghts.hpp"
#include "clumpkit/dem/piling/piling_readout.hpp"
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
  check_mpi_processes(processes);
  if (e == PilingEngine::liggghts) require_liggghts();
}

std::string pile_fingerprint(const PilingConfig& c, const shape::Clump& clump, PilingEngine e) {
  return piling_fingerprint(c, clump) + "-" + piling_engine_name(e);
}

namespace {

// What run_pile and collect_pile write beside a pile: result.json, profile.svg and pile.toml.
ReposeResult finish_pile(ReposeResult r, const PilingConfig& c, const shape::Clump& clump, const PileRequest& request) {
  r.fingerprint = pile_fingerprint(c, clump, request.engine);
  write_file_atomically(request.dir / "pile.toml", piling_config_toml(c));
  write_file_atomically(request.dir / "result.json", repose_json(r, c));
  write_file_atomically(request.dir / "profile.svg", repose_svg(r, c));
  return r;
}

LiggghtsOptions deck_options(const PileRequest& request) {
  LiggghtsOptions o;
  o.dir = request.dir / "liggghts";
  o.processes = request.processes;
  return o;
}

}  // namespace

void write_pile_deck(const PilingConfig& c, const shape::Clump& clump, const PileRequest& request) {
  const LiggghtsOptions o = deck_options(request);
  for (const char* f : {"fill.dump", "final.dump", "log.liggghts", "run.out"}) std::filesystem::remove(o.dir / f);
  write_piling_deck(c, clump, o);
}

bool pile_deck_ran(const PileRequest& request) { return std::filesystem::exists(deck_options(request).dir / "final.dump"); }

ReposeResult collect_pile(const PilingConfig& c, const shape::Clump& clump, const PileRequest& request) {
  return finish_pile(read_piling_liggghts(c, clump, deck_options(request)), c, clump, request);
}

ReposeResult run_pile(const PilingConfig& c, const shape::Clump& clump, const PileRequest& request) {
  check_piling_engine(request.engine, request.processes);
  std::filesystem::create_directories(request.dir);
  write_file_atomically(request.dir / "pile.toml", piling_config_toml(c));  // what `clumpkit repose DIR` measures with
  ReposeResult r;
  if (request.engine == PilingEngine::liggghts) {
    r = run_piling_liggghts(c, clump, deck_options(request));
  } else {
    PilingControl control;
    control.dir = request.dir;
    control.resume = request.resume;
    control.frames = request.frames;
    control.progress = request.progress;
    r = run_piling(c, clump, control);
  }
  return finish_pile(std::move(r), c, clump, request);
}

std::optional<ReposeResult> finished_pile(const PilingConfig& c, const shape::Clump& clump, const PileRequest& request) {
  const auto path = request.dir / "result.json";
  if (!std::filesystem::exists(path)) return std::nullopt;
  ReposeResult r = repose_from_json(path);
  if (r.failed || r.fingerprint != pile_fingerprint(c, clump, request.engine)) return std::nullopt;
  return r;
}

}  // namespace clumpkit::dem
