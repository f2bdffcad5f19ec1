// clumpkit repose FILE|PILE_DIR [--preset P] [--config PILE.toml] [--scale S] [--clump CLUMP.json] [--json]
// The piling read-out of any engine's final state (a clumpkit VTP frame, a LIGGGHTS dump). Given a
// pile's directory, or a file inside one, the box and read-out are the pile's own (its pile.toml).
#include "cli.hpp"
#include "clumpkit/dem/piling/piling_readout.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump_file.hpp"
#include "pile_run.hpp"

#include <fmt/format.h>

#include <memory>
#include <optional>

namespace clumpkit::cli {
namespace {

struct ReposeArgs {
  std::string file, config, clump, preset;  // preset "": the pile's own, else paper
  std::optional<double> scale;
  bool json = false;
};

// The pile directory that `path` is (or lies in, as DIR/final.vtp or DIR/frames/frame_K.vtp):
// the nearest that holds a pile.toml.
std::optional<std::filesystem::path> pile_directory(const std::filesystem::path& path) {
  std::filesystem::path d = std::filesystem::is_directory(path) ? path : path.parent_path();
  for (int up = 0; up < 3 && !d.empty(); ++up, d = d.parent_path()) {
    if (std::filesystem::exists(d / "pile.toml")) return d;
    if (d == d.parent_path()) break;
  }
  return std::nullopt;
}

// A pile directory's final state: final.vtp (native), else the LIGGGHTS deck's final dump.
std::filesystem::path final_state_in(const std::filesystem::path& dir) {
  for (const auto& f : {dir / "final.vtp", dir / "liggghts" / "final.dump"})
    if (std::filesystem::exists(f)) return f;
  throw Error(fmt::format("'{}' is a directory with no final state (final.vtp, liggghts/final.dump): the pile has not finished; "
                          "give one of its frames (frames/frame_K.vtp) or let it finish (clumpkit pile ... --resume)",
                          dir.string()));
}

void repose(const ReposeArgs& a) {
  const std::filesystem::path given = a.file;
  const auto pile_dir = pile_directory(given);
  if (std::filesystem::is_directory(given) && !pile_dir)
    throw Error(fmt::format("'{}' is a directory but not a pile's (no pile.toml): give a state file", a.file));
  const std::filesystem::path file = std::filesystem::is_directory(given) ? final_state_in(given) : given;
  const bool own_box = pile_dir && a.preset.empty() && a.config.empty() && !a.scale;
  dem::PilingConfig c;
  if (own_box) {
    c = dem::load_piling_config(*pile_dir / "pile.toml");
  } else {
    if (pile_dir) warn(fmt::format("measuring in the box the options give, not the pile's own ({})", (*pile_dir / "pile.toml").string()));
    const dem::PilingConfig base = dem::piling_preset(a.preset.empty() ? "paper" : a.preset, "--preset");
    c = a.config.empty() ? base : dem::load_piling_config(a.config, base);
    apply_scale_option(c, a.scale);
  }
  const auto state = dem::read_final_state(file);
  dem::check_state_is_a_pile_of(c, state, fmt::format("'{}'", file.string()));
  double d_eq = 0;
  std::string d_eq_from;
  if (!a.clump.empty()) {
    d_eq = dem::equivalent_diameter(shape::read_clump_file(a.clump).clump), d_eq_from = "from " + a.clump;
  } else if (pile_dir && std::filesystem::exists(*pile_dir / "result.json")) {
    d_eq = dem::repose_from_json(*pile_dir / "result.json").equivalent_diameter, d_eq_from = "the pile's";
  }
  if (!(d_eq > 0)) d_eq = dem::state_equivalent_diameter(state), d_eq_from = "from the seeds in the file";
  dem::ReposeResult r;
  dem::read_out(c, state, d_eq, r);
  r.spheres = static_cast<int>(state.size());
  if (a.json) {
    fmt::print("{}", dem::repose_json(r, c));
    return;
  }
  fmt::print("{}: {} spheres of {} seeds in a box {:.1f} x {:.1f} x {:.1f} mm (scale {:g}{}); d_eq {:.3f} mm ({}), bins {:.3f} mm\n",
             file.string(), state.size(), r.seeds_in_state, c.L() * 1e3, c.H() * 1e3, c.W() * 1e3, c.scale,
             own_box ? ", the pile's own" : "", d_eq * 1e3, d_eq_from, c.bin_diameters * d_eq * 1e3);
  for (const auto& n : r.notes) warn(n);
  fmt::print("{}", repose_summary(r));
}

}  // namespace

void add_repose_command(CLI::App& app, Status&) {
  auto a = std::make_shared<ReposeArgs>();
  CLI::App* cmd = app.add_subcommand("repose", "measure the angles of a piling test's final state written by any engine");
  cmd->add_option("FILE", a->file, "a pile's directory (its final state, box and read-out), a VTK XML file (.vtp/.vtu in any data "
                                   "mode) with radius and body_id point arrays, or a LIGGGHTS/LAMMPS text dump (id mol x y z "
                                   "radius [vx vy vz])")
      ->required();
  cmd->add_option("--preset", a->preset, "the preset the pile ran with: paper, study or quick (default: the pile's own when FILE is "
                                         "in a pile's directory, else paper)");
  cmd->add_option("--config", a->config, "the piling config the pile ran with (TOML): the box and the read-out keys");
  cmd->add_option("--scale", a->scale, "box scale the pile ran at")->check(bounded(box_scale_bound));
  cmd->add_option("--clump", a->clump, "the clump file: its d_eq sets the bins (else the pile's, or estimated from the seeds in FILE)");
  cmd->add_flag("--json", a->json, "print result.json's keys");
  cmd->callback([a] { repose(*a); });
}

}  // namespace clumpkit::cli
