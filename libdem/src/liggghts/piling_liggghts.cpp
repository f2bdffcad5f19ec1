#include "clumpkit/dem/liggghts/piling_liggghts.hpp"

#include "clumpkit/atomic_file.hpp"
#include "clumpkit/dem/piling/piling_readout.hpp"
#include "clumpkit/error.hpp"
#include "liggghts/liggghts_deck.hpp"
#include "piling/piling_walls.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <sstream>

namespace clumpkit::dem {
namespace {

using P = PilingProtocol;

bool on_path(const std::string& program) {
  return std::system(fmt::format("command -v '{}' >/dev/null 2>&1", program).c_str()) == 0;
}

}  // namespace

void write_piling_deck(const PilingConfig& c, const shape::Clump& clump, const LiggghtsOptions& o) {
  const PilingPlan plan = plan_piling(c, clump);
  std::filesystem::create_directories(o.dir);
  const double L = c.L(), W = c.W(), z = c.divider(), a = c.plate();
  for (const PilingWall& wall : piling_walls(c))
    write_file_atomically(o.dir / (wall.name + ".stl"), deck::stl(wall.name, wall.vertices, wall.triangles));
  write_file_atomically(o.dir / "clump.multisphere", deck::multisphere_file(clump));

  const std::vector<double> scales = size_class_scales(c);  // the native engine's classes
  const deck::SizeClasses sizes = deck::size_classes(clump, scales, c.seed);
  // Atom types: 1 the seed, 2 glass, 3 steel.
  const deck::ContactModel contacts =
      deck::contact_model({{youngs_modulus(c.seed_shear_modulus, c.seed_poisson), c.seed_poisson},
                           {youngs_modulus(c.glass_shear_modulus, c.glass_poisson), c.glass_poisson},
                           {youngs_modulus(c.steel_shear_modulus, c.steel_poisson), c.steel_poisson}},
                          {c.seed_seed, c.seed_glass, c.seed_steel}, c.rolling);
  const std::string& model = contacts.model;
  std::string d = "# clumpkit piling test (docs/piling.md): the paper's two-compartment box, SI units\n"
                  "atom_style sphere\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\nunits si\n";
  d += fmt::format("region domain block -0.001 {} -0.001 {} -0.001 {} units box\ncreate_box 3 domain\n", L + 0.001, W + 0.001,
                   std::max(c.H(), plan.insert_top) + 0.002);
  d += fmt::format("neighbor {:.6g} bin\nneigh_modify delay 0\nhard_particles yes  # the glass and steel walls are stiffer than 1 GPa\n", 0.5 * clump.max_radius());
  d += contacts.lines;
  d += fmt::format("fix gravi all gravity {} vector 0.0 0.0 -1.0\n", P::gravity);
  d += fmt::format("fix w1 all wall/gran {0} primitive type 2 zplane 0.0\nfix w2 all wall/gran {0} primitive type 2 xplane 0.0\n"
                   "fix w3 all wall/gran {0} primitive type 2 xplane {1:.17g}\nfix w4 all wall/gran {0} primitive type 2 yplane 0.0\n"
                   "fix w5 all wall/gran {0} primitive type 2 yplane {2:.17g}\n",
                   model, L, W);
  for (const char* m : {"plateL", "plateR", "panelL", "panelR"}) d += fmt::format("fix {0} all mesh/surface file {0}.stl type 3\n", m);
  d += "fix meshes all wall/gran " + model + " mesh n_meshes 4 meshes plateL plateR panelL panelR\n";
  d += sizes.lines;
  const long insertion_seed = sizes.insertion_seed;
  d += fmt::format("region ins block 0 {:.17g} 0 {:.17g} {:.17g} {:.17g} units box\n", L, W, z + P::insert_gap, plan.insert_top);
  d += fmt::format("fix ins all insert/pack seed {} distributiontemplate pdd1 insert_every once overlapcheck yes orientation random "
                   "all_in yes particles_in_region {} region ins ntry_mc 100000\n",
                   insertion_seed, plan.bodies);
  d += "fix integr all multisphere allow_group_and_set yes\n";  // for mass(all) in the rest check
  const long check = std::max(1L, std::lround(P::deck_rest_check_every / plan.time_step));
  const double fall = std::sqrt(2 * (plan.insert_top - z) / P::gravity);
  const long max_steps = std::lround(c.max_time / plan.time_step);
  d += deck::rest_thermo(plan.time_step, check);
  d += fmt::format("run {}\n", std::lround((fall + P::settle_min) / plan.time_step)) + deck::rest_loop("fill", check, c.rest_speed, max_steps / 2);
  d += fmt::format("region above block INF INF INF INF {:.17g} INF units box\ndelete_atoms region above\n", z + c.fill());
  // The rest of a struck body's spheres go on the following steps: dump the fill after them.
  d += "run 10\ndump fill all custom 1 fill.dump id id_multisphere x y z radius\nrun 1\nundump fill\n";
  const double open = (0.5 * L - a) / c.panel_speed;
  d += fmt::format("fix movL all move/mesh mesh panelL linear {0:.9g} 0 0\nfix movR all move/mesh mesh panelR linear {1:.9g} 0 0\n"
                   "run {2}\nunfix movL\nunfix movR\n",
                   -c.panel_speed, c.panel_speed, std::lround(open / plan.time_step));
  if (c.drain_end == DrainEnd::rest) {
    d += fmt::format("run {}\n", std::lround(P::drain_min / plan.time_step)) + deck::rest_loop("drain", check, c.rest_speed, max_steps);
  } else {
    // LIGGGHTS cannot read the angles while it runs: the drain ends when fewer than
    // moving_fraction of the spheres move faster than moving_speed, at least converge_window
    // after the panels stopped (docs/piling.md says how this differs from the native rule).
    d += fmt::format("variable fast atom \"vx*vx+vy*vy+vz*vz > {:.9g}\"\ncompute nfast all reduce sum v_fast\n"
                     "variable frac equal c_nfast/(atoms+1e-30)\nthermo_style custom step atoms ke v_vrms v_frac\n"
                     "run {}\nlabel drain\nrun {}\nif \"${{frac}} >= {} && ${{st}} < {}\" then \"jump SELF drain\"\n",
                     c.moving_speed * c.moving_speed, std::lround(c.converge_window / plan.time_step),
                     std::max(1L, std::lround(c.readout_every / plan.time_step)), c.moving_fraction, max_steps);
  }
  d += "dump final all custom 1 final.dump id id_multisphere x y z radius vx vy vz\nrun 1\n";
  write_file_atomically(o.dir / "in.piling", d);
}

std::string liggghts_template_fix(const std::string& id, long seed, const shape::Clump& clump, double scale, int type,
                                  const std::string& spheres_file) {
  const Eigen::Matrix3d I = clump.inertia();
  const double s5 = std::pow(scale, 5);  // m ~ s^3, I ~ s^5
  return fmt::format("fix {0} all particletemplate/multisphere {1} atom_type 1 density constant {2:.17g} volume_limit 1e-18 "
                     "nspheres {3} ntry 1000000 spheres file {4} scale {5:.17g} type {6} mass {7:.17g} "
                     "inertia_tensor {8:.17g} 0 0 {9:.17g} 0 {10:.17g} use_density\n",
                     id, seed, clump.density, clump.spheres.size(), spheres_file, scale, type, clump.mass() * scale * scale * scale,
                     I(0, 0) * s5, I(1, 1) * s5, I(2, 2) * s5);
}

void check_mpi_processes(int processes) {
  if (processes < 1) throw Error(fmt::format("the number of MPI processes must be at least 1 (got {})", processes));
}

void require_liggghts(const std::string& executable) {
  if (!on_path(executable))
    throw Error(fmt::format("'{}' is not installed; run scripts/install-deps (Debian package liggghts) or use the native engine",
                            executable));
  if (!on_path("mpirun")) throw Error("mpirun is not installed; run scripts/install-deps (Debian package openmpi-bin)");
}

ReposeResult run_piling_liggghts(const PilingConfig& c, const shape::Clump& clump, const LiggghtsOptions& o) {
  require_liggghts(o.executable);
  check_mpi_processes(o.processes);
  for (const char* f : {"fill.dump", "final.dump", "log.liggghts"}) std::filesystem::remove(o.dir / f);
  write_piling_deck(c, clump, o);  // plans the pile first: a box too small for the seeds throws before any file
  const auto t0 = std::chrono::steady_clock::now();
  deck::run_deck(o, "in.piling");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ReposeResult r = read_piling_liggghts(c, clump, o);
  r.wall_seconds = wall;
  return r;
}

ReposeResult read_piling_liggghts(const PilingConfig& c, const shape::Clump& clump, const LiggghtsOptions& o) {
  const PilingPlan plan = plan_piling(c, clump);
  for (const char* f : {"fill.dump", "final.dump", "log.liggghts"})
    if (!std::filesystem::exists(o.dir / f))
      throw Error(fmt::format("{} is not there: the deck in {} has not run to its end", f, o.dir.string()));
  ReposeResult r;
  // The struck fill: whole bodies (delete_atoms takes a body with any of its spheres), and a
  // body's mass is m0 s^3 with s^3 = sum r^3 over its spheres / sum r^3 of the template.
  const auto fill = read_final_state(o.dir / "fill.dump");
  double r3_template = 0, r3 = 0;
  for (const auto& s : clump.spheres) r3_template += std::pow(s.radius, 3);
  for (const auto& s : fill) r3 += std::pow(s.xyzr[3], 3);
  r.particles = static_cast<int>(fill.size() / clump.spheres.size());
  r.bulk_density = clump.mass() * r3 / r3_template / (c.L() * c.W() * c.fill());
  r.solid_fraction = r.bulk_density / clump.density;
  const auto final_rows = read_final_state(o.dir / "final.dump");
  r.spheres = static_cast<int>(final_rows.size());
  if (final_rows.size() != fill.size())
    r.notes.push_back(fmt::format("LIGGGHTS lost {} spheres between the strike and the end", fill.size() - final_rows.size()));
  r.time_step = plan.time_step;
  read_out(c, final_rows, equivalent_diameter(clump), r);
  // Simulated time and rest from the log's last thermo line.
  const deck::ThermoTail tail = deck::read_thermo_tail(o.dir / "log.liggghts");
  const long last_step = tail.last_step;
  const double last_v = tail.last_vrms;
  r.simulated_seconds = last_step * plan.time_step;
  r.came_to_rest = last_step < std::lround(c.max_time / plan.time_step);
  r.drain_end = r.came_to_rest ? (c.drain_end == DrainEnd::rest ? "rest" : "moving_fraction") : "max_time";
  if (!r.came_to_rest)
    r.notes.push_back(fmt::format("LIGGGHTS stopped at max_time {:g} s before the drain ended (rms speed {:.3g} m/s)", c.max_time, last_v));
  return r;
}

}  // namespace clumpkit::dem
