// clumpkit repose FILE [--preset P] [--config PILE.toml] [--scale S] [--clump CLUMP.json] [--json]
// The piling read-out of any engine's final state (a clumpkit VTP frame, a LIGGGHTS dump).
#include "cli.hpp"
#include "clumpkit/dem/piling_readout.hpp"
#include "clumpkit/shape/clump_file.hpp"
#include "pile_run.hpp"

#include <fmt/format.h>

#include <memory>

namespace clumpkit::cli {
namespace {

struct ReposeArgs {
  std::string file, config, clump, preset = "paper";
  std::optional<double> scale;
  bool json = false;
};

void repose(const ReposeArgs& a) {
  const dem::PilingConfig base = dem::piling_preset(a.preset, "--preset");
  dem::PilingConfig c = a.config.empty() ? base : dem::load_piling_config(a.config, base);
  apply_scale_option(c, a.scale);
  const auto state = dem::read_final_state(a.file);
  const double d_eq = a.clump.empty() ? dem::state_equivalent_diameter(state) : dem::equivalent_diameter(shape::read_clump_file(a.clump).clump);
  dem::ReposeResult r;
  dem::read_out(c, state, d_eq, r);
  r.spheres = static_cast<int>(state.size());
  if (a.json) {
    fmt::print("{}", dem::repose_json(r, c));
    return;
  }
  fmt::print("{}: {} spheres of {} seeds in a box {:.1f} x {:.1f} x {:.1f} mm (scale {:g}); d_eq {:.3f} mm ({}), bins {:.3f} mm\n",
             a.file, state.size(), r.seeds_in_state, c.L() * 1e3, c.H() * 1e3, c.W() * 1e3, c.scale, d_eq * 1e3,
             a.clump.empty() ? "from the seeds in the file" : "from " + a.clump, c.bin_diameters * d_eq * 1e3);
  for (const auto& n : r.notes) warn(n);
  fmt::print("{}", repose_summary(r));
}

}  // namespace

void add_repose_command(CLI::App& app, Status&) {
  auto a = std::make_shared<ReposeArgs>();
  CLI::App* cmd = app.add_subcommand("repose", "measure the angles of a piling test's final state written by any engine");
  cmd->add_option("FILE", a->file, "a clumpkit VTP frame, or a LIGGGHTS/LAMMPS text dump (id mol x y z radius [vx vy vz])")->required();
  cmd->add_option("--preset", a->preset, "the preset the pile ran with: paper, study or quick")->default_val("paper");
  cmd->add_option("--config", a->config, "the piling config the pile ran with (TOML): the box and the read-out keys");
  cmd->add_option("--scale", a->scale, "box scale the pile ran at");
  cmd->add_option("--clump", a->clump, "the clump file: its d_eq sets the bins (else estimated from the seeds in FILE)");
  cmd->add_flag("--json", a->json, "print result.json's keys");
  cmd->callback([a] { repose(*a); });
}

}  // namespace clumpkit::cli
