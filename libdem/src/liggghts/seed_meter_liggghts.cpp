#include "clumpkit/dem/liggghts/seed_meter_liggghts.hpp"

#include "clumpkit/atomic_file.hpp"
#include "clumpkit/dem/piling/piling_readout.hpp"
#include "clumpkit/error.hpp"
#include "liggghts/liggghts_deck.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace clumpkit::dem {
namespace {

using P = PilingProtocol;

// The number a `print "MARK N"` of the deck put in the log; -1 when the deck did not get there.
long printed_number(const std::filesystem::path& log, const std::string& mark) {
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(mark, 0) == 0) return std::stol(line.substr(mark.size()));
  return -1;
}

// A body's spheres summed as a dump gives them: their count and r^3-weighted centre (r^3: the
// mass of a size class scales with it, so this is the centre of the spheres' volumes).
struct BodySpheres {
  std::size_t n = 0;
  double r3 = 0;
  Eigen::Vector3d r3x = Eigen::Vector3d::Zero();
  void add(const Eigen::Vector3d& x, double r) { ++n, r3 += r * r * r, r3x += r * r * r * x; }
  Eigen::Vector3d centre() const { return r3x / r3; }
};

}  // namespace

void write_meter_deck(const MeterConfig& c, const shape::Clump& clump, const LiggghtsOptions& o) {
  const MeterPlan plan = plan_meter(c, clump);
  const MeterGeometry& geo = plan.geometry;
  std::filesystem::create_directories(o.dir);
  write_file_atomically(o.dir / "plate.stl", deck::stl("plate", geo.plate.rest, geo.plate.triangles));
  write_file_atomically(o.dir / "front_wall.stl", deck::stl("front_wall", geo.front.rest, geo.front.triangles));
  write_file_atomically(o.dir / "clump.multisphere", deck::multisphere_file(clump));
  const deck::SizeClasses sizes = deck::size_classes(clump, plan.scales, c.seed);
  // Atom types: 1 the seed, 2 steel (the plate, the case).
  const deck::ContactModel contacts =
      deck::contact_model({{youngs_modulus(c.seed_shear_modulus, c.seed_poisson), c.seed_poisson},
                           {youngs_modulus(c.steel_shear_modulus, c.steel_poisson), c.steel_poisson}},
                          {c.seed_seed, c.seed_steel}, c.rolling);
  const std::string& model = contacts.model;
  // The domain: the walls and the insertion region, the tongue's fall to below the sensor, with
  // room for the seeds the rising tongue throws up and forward (a fixed boundary loses what
  // leaves it; the native sensor is a plane without edges, and these seeds cross it too).
  Eigen::Vector3d hi = geo.hopper_hi;
  for (const auto* m : {&geo.plate, &geo.front})
    for (const auto& v : m->rest) hi = hi.cwiseMax(v);
  const double ahead = 0.15, above = 0.05, below = 0.05;  // m: a seed thrown at 1 m/s flies ~0.1 m before it falls past the sensor
  const double x0 = -0.001, x1 = c.plate_width + 0.001;
  const double y0 = -c.pivot_to_wall - 0.001, y1 = hi.y() + ahead;
  const double z0 = geo.sensor_z - 2 * plan.reach - below, z1 = std::max(hi.z(), plan.insert_top) + above;
  const double dt = plan.time_step;
  const long check = std::max(1L, std::lround(P::deck_rest_check_every / dt));
  const long frame = std::max(1L, std::lround(1e-3 / dt));  // crossings to the millisecond
  const long fill_steps = std::lround(c.max_fill_time / dt);

  std::string d = "# clumpkit seed meter (docs/seed-meter.md): the paper's oscillating seed metering device, SI units\n"
                  "atom_style sphere\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\nunits si\n";
  d += fmt::format("region domain block {:.9g} {:.9g} {:.9g} {:.9g} {:.9g} {:.9g} units box\ncreate_box 2 domain\n", x0, x1, y0, y1, z0, z1);
  d += fmt::format("neighbor {:.6g} bin\nneigh_modify delay 0\nhard_particles yes  # the steel walls are stiffer than 1 GPa\n",
                   0.5 * clump.max_radius());
  d += contacts.lines;
  d += fmt::format("fix gravi all gravity {} vector 0.0 0.0 -1.0\n", P::gravity);
  d += fmt::format("fix w1 all wall/gran {0} primitive type 2 xplane 0.0\nfix w2 all wall/gran {0} primitive type 2 xplane {1:.17g}\n"
                   "fix w3 all wall/gran {0} primitive type 2 yplane {2:.17g}\n",
                   model, c.plate_width, -c.pivot_to_wall);
  d += "fix plate all mesh/surface file plate.stl type 2\nfix front all mesh/surface file front_wall.stl type 2\n";
  d += "fix meshes all wall/gran " + model + " mesh n_meshes 2 meshes plate front\n";
  d += sizes.lines;
  d += fmt::format("region ins block {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} units box\n", geo.hopper_lo.x(), geo.hopper_hi.x(),
                   geo.hopper_lo.y(), geo.hopper_hi.y(), geo.hopper_lo.z(), geo.hopper_hi.z());
  d += fmt::format("fix ins all insert/pack seed {} distributiontemplate pdd1 insert_every once overlapcheck yes orientation random "
                   "all_in yes particles_in_region {} region ins ntry_mc 100000\n",
                   sizes.insertion_seed, c.seeds);
  d += "fix integr all multisphere allow_group_and_set yes\n";  // for mass(all) in the rest check
  d += deck::rest_thermo(dt, check);
  d += "thermo_modify lost ignore norm no  # seeds past the sensor are deleted; one thrown out of the domain is not an error\n";
  // The sensor: every sphere within two seed reaches above it and below, every millisecond.
  d += fmt::format("dump cross all custom {} crossings.dump id id_multisphere z radius\ndump_modify cross thresh z < {:.17g}\n", frame,
                   geo.sensor_z + 2 * plan.reach);
  d += fmt::format("region gone block INF INF INF INF INF {:.17g} units box\n", geo.sensor_z - 2 * plan.reach);
  // The fill: the fall, then until the rms speed is below rest_speed (or max_fill_time), then the
  // native rule's quiet window more (LIGGGHTS checks the speed only between runs).
  d += fmt::format("run {}\n", std::lround(plan.fall_time / dt)) + deck::rest_loop("fill", check, c.rest_speed, fill_steps) +
       fmt::format("run {}\n", std::lround(P::settle_window / dt));
  // The oscillations: the plate's angular rate of plate_angle_profile (down by the angle in the
  // opening time, up in the return time, at rest to the period's end), from the step they start.
  const double a = c.angle();
  d += "variable s0 equal ${st}\nvariable na equal atoms\nvariable n0 equal ${na}\n"
       "print \"clumpkit oscillations start at step ${s0}\"\nprint \"clumpkit spheres at the start ${n0}\"\n";
  d += fmt::format("variable tt equal (step-v_s0)*{:.17g}\nvariable k equal floor(v_tt/{:.17g})\nvariable ph equal v_tt-v_k*{:.17g}\n", dt,
                   c.period, c.period);
  d += fmt::format("variable omega equal (v_k<{})*((v_ph<{:.17g})*({:.17g})+(v_ph>={:.17g})*(v_ph<{:.17g})*({:.17g}))\n", c.oscillations,
                   c.opening_time, -a / c.opening_time, c.opening_time, c.stroke(), a / c.return_time);
  const Eigen::Vector3d& q = geo.plate.motion.axis_point;
  const Eigen::Vector3d& ax = geo.plate.motion.axis;
  d += fmt::format("fix swing all move/mesh mesh plate rotate/variable origin {:.17g} {:.17g} {:.17g} axis {:.17g} {:.17g} {:.17g} omega v_omega\n",
                   q.x(), q.y(), q.z(), ax.x(), ax.y(), ax.z());
  // One period more than the oscillations: the last one's seeds are still falling.
  const long end_steps = std::lround((c.oscillations + 1) * c.period / dt);
  d += fmt::format("variable end equal v_s0+{}\nlabel osc\nrun {}\ndelete_atoms region gone\nif \"${{st}} < ${{end}}\" then \"jump SELF osc\"\n",
                   end_steps, check);
  d += "dump final all custom 1 final.dump id id_multisphere x y z radius\nrun 1\n";
  write_file_atomically(o.dir / "in.meter", d);
}

DumpCrossings read_dump_crossings(const std::filesystem::path& dump, const shape::Clump& clump, double sensor_z, double time_step) {
  std::ifstream in(dump);
  if (!in) throw Error(fmt::format("cannot read {}: the LIGGGHTS run wrote no crossings dump", dump.string()));
  double r3_template = 0;
  for (const auto& s : clump.spheres) r3_template += std::pow(s.radius, 3);
  const std::size_t spheres = clump.spheres.size();
  DumpCrossings out;
  std::set<long> counted;
  long step = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
      in >> step;
    } else if (line.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {  // then the box and the ATOMS rows, read here
      long n = 0;
      in >> n;
      std::getline(in, line);
      for (int k = 0; k < 4; ++k) std::getline(in, line);  // ITEM: BOX BOUNDS and its three lines
      std::getline(in, line);                               // ITEM: ATOMS ...
      std::map<long, BodySpheres> bodies;
      for (long i = 0; i < n && std::getline(in, line); ++i) {
        std::istringstream row(line);
        long id, mol;
        double z, r;
        if (!(row >> id >> mol >> z >> r)) throw Error(fmt::format("{}: a row of step {} is not 'id id_multisphere z radius'", dump.string(), step));
        bodies[mol].add({0, 0, z}, r);
      }
      for (const auto& [mol, s] : bodies) {
        if (s.n != spheres || s.centre().z() >= sensor_z || !counted.insert(mol).second) continue;
        out.events.push_back({.time = static_cast<double>(step) * time_step, .counter = 0, .body = static_cast<std::uint64_t>(mol)});
        out.masses.push_back(clump.mass() * s.r3 / r3_template);
      }
    }
  }
  return out;
}

MeterResult run_meter_liggghts(const MeterConfig& c, const shape::Clump& clump, const LiggghtsOptions& o, const MeterControl& control) {
  require_liggghts(o.executable);
  check_mpi_processes(o.processes);
  const MeterPlan plan = plan_meter(c, clump);
  for (const char* f : {"crossings.dump", "final.dump", "log.liggghts"}) std::filesystem::remove(o.dir / f);
  write_meter_deck(c, clump, o);
  const auto t0 = std::chrono::steady_clock::now();
  deck::run_deck(o, "in.meter");
  MeterResult r;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.time_step = plan.time_step;
  const long s0 = printed_number(o.dir / "log.liggghts", "clumpkit oscillations start at step ");
  if (s0 < 0) throw Error(fmt::format("LIGGGHTS ended before the oscillations started; see {}", (o.dir / "log.liggghts").string()));
  const DumpCrossings seen = read_dump_crossings(o.dir / "crossings.dump", clump, plan.geometry.sensor_z, plan.time_step);
  if (!control.dir.empty()) {
    CounterState state;
    state.events = seen.events;
    write_file_atomically(control.dir / "crossings.csv", count_events_csv({Counter{.name = "sensor"}}, state));
  }
  tally_meter(c, {.start = static_cast<double>(s0) * plan.time_step, .crossings = seen.events, .masses = seen.masses, .cut_times = {}, .cut_limit = 0}, r);
  const long n0 = printed_number(o.dir / "log.liggghts", "clumpkit spheres at the start ");
  r.spheres = static_cast<int>(n0);
  r.seeds = static_cast<int>(n0 / static_cast<long>(clump.spheres.size()));
  if (r.seeds < c.seeds) r.notes.push_back(fmt::format("only {} of {} seeds fitted the insertion region", r.seeds, c.seeds));
  // Where the others are at the end: behind the front wall (the hopper) or in front, above the sensor.
  std::map<long, BodySpheres> bodies;
  for (const auto& s : read_final_state(o.dir / "final.dump")) bodies[s.body].add(s.xyzr.head<3>(), s.xyzr[3]);
  for (const auto& [body, s] : bodies)
    if (s.centre().z() >= plan.geometry.sensor_z) ++(s.centre().y() < 0 ? r.left_in_hopper : r.outside);
  const deck::ThermoTail tail = deck::read_thermo_tail(o.dir / "log.liggghts");
  r.simulated_seconds = static_cast<double>(tail.last_step) * plan.time_step;
  r.sphere_steps = tail.sphere_steps;
  if (c.clearance <= 0)
    r.notes.push_back("LIGGGHTS cuts no seed: a seed crushed in a closing hole stays in the run, overlapping (the native engine cuts it)");
  return r;
}

}  // namespace clumpkit::dem
