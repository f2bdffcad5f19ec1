// libdem against LIGGGHTS 3.8 on the same multi-sphere pour: the same 9-sphere sesame clumps
// (exact union mass and inertia), box, materials, Hertz-Mindlin + cdt rolling friction, time
// step and step counts; each code draws its own random non-overlapping insertion in the same
// region. Sphere-steps per second in the pour phase and the settled phase, for our engine on
// one and two threads and for LIGGGHTS on one and two MPI processes.
//
//   bench_dem_vs_liggghts CLUMP.json [--clumps N] [--pour S] [--settle S] [--ours-only T] [--sort-every K] [--dir D]
#include "clumpkit/dem/engine/insertion.hpp"
#include "clumpkit/dem/engine/neighbour_list.hpp"
#include "clumpkit/dem/liggghts/piling_liggghts.hpp"
#include "clumpkit/dem/engine/step.hpp"
#include "clumpkit/shape/clump_file.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

using namespace clumpkit;
using namespace clumpkit::dem;

namespace {

struct Setup {
  shape::Clump clump;
  int clumps = 2000;
  double side = 26e-3, top = 60e-3;   // box side, insertion region top (m)
  double youngs = 5e6, poisson = 0.3, restitution = 0.4, friction = 0.5, rolling = 0.05;
  double dt = 3e-6, pour = 0.12, settle = 0.03;  // s
  int sort_every = World{}.sort_every;           // ours: steps between reorderings by place (0: never)
  long pour_steps() const { return std::lround(pour / dt); }
  long settle_steps() const { return std::lround(settle / dt); }
};

struct Phase {
  double seconds = 0;
  long steps = 0;
  std::size_t spheres = 0;
  double rate() const { return spheres * static_cast<double>(steps) / seconds; }  // sphere-steps per second
};

struct Outcome {
  Phase pour, settle;
  double memory_per_sphere = 0;  // bytes
  double bed_height = 0;         // mean body centre height, m
  std::size_t contacts = 0;
  std::uint64_t fingerprint = 0;  // of the final state, to compare thread counts
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::uint64_t fingerprint(const World& w) {  // FNV-1a over the bodies' positions and velocities
  std::uint64_t h = 1469598103934665603ULL;
  for (const auto& b : w.bodies)
    for (double x : {b.x.x(), b.x.y(), b.x.z(), b.v.x(), b.v.y(), b.v.z(), b.L.x(), b.L.y(), b.L.z()}) {
      unsigned char c[8];
      std::memcpy(c, &x, 8);
      for (unsigned char k : c) h = (h ^ k) * 1099511628211ULL;
    }
  return h;
}

Outcome run_ours(const Setup& s, int threads) {
  World w;
  w.threads = threads;
  w.sort_every = s.sort_every;
  w.materials = {{{s.youngs, s.poisson}, s.clump.density}};
  set_interaction(w, 0, 0, {s.restitution, s.friction, s.rolling});
  w.rolling = RollingModel::cdt;
  w.gravity = {0, 0, -9.81};
  const double L = s.side;
  w.planes = {{{0, 0, 0}, {0, 0, 1}, 0}, {{0, 0, 0}, {1, 0, 0}, 0}, {{L, 0, 0}, {-1, 0, 0}, 0},
              {{0, 0, 0}, {0, 1, 0}, 0}, {{0, L, 0}, {0, -1, 0}, 0}};
  Insertion how;
  how.lo = {0, 0, 2e-3};
  how.hi = {L, L, s.top};
  how.count = s.clumps;
  how.seed = 11;
  how.max_attempts_per_body = 100000;
  const int got = insert_bodies(w, body_template(s.clump), how).inserted;
  if (got < s.clumps) throw std::runtime_error(fmt::format("only {} of {} clumps fit the region", got, s.clumps));
  w.dt = s.dt;
  Outcome o;
  const auto phase = [&](long steps) {
    Phase p;
    p.steps = steps, p.spheres = w.spheres.size();
    const auto t0 = std::chrono::steady_clock::now();
    for (long k = 0; k < steps; ++k) step(w);
    p.seconds = seconds_since(t0);
    return p;
  };
  o.pour = phase(s.pour_steps());
  o.settle = phase(s.settle_steps());
  o.memory_per_sphere = static_cast<double>(memory_bytes(w)) / static_cast<double>(w.spheres.size());
  for (const auto& b : w.bodies) o.bed_height += b.x.z() / static_cast<double>(w.bodies.size());
  o.contacts = contact_count(w);
  o.fingerprint = fingerprint(w);
  std::fprintf(stderr, "  ours, %d thread(s): %ld neighbour-list builds, %.1f list entries and %.2f contacts per sphere at the end\n", threads,
               neighbour_list_stats(w).builds, double(neighbour_list_stats(w).entries) / double(w.spheres.size()), double(o.contacts) / double(w.spheres.size()));
  return o;
}

std::string deck(const Setup& s) {
  const shape::Clump& c = s.clump;
  const double L = s.side;
  std::string d =
      "atom_style sphere\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\nunits si\n";
  d += fmt::format("region domain block 0 {0} 0 {0} 0 {1} units box\ncreate_box 1 domain\n", L, s.top + 2e-3);
  d += fmt::format("neighbor {} bin\nneigh_modify delay 0\n", 0.5 * c.max_radius());
  d += fmt::format("fix m1 all property/global youngsModulus peratomtype {}\n"
                   "fix m2 all property/global poissonsRatio peratomtype {}\n"
                   "fix m3 all property/global coefficientRestitution peratomtypepair 1 {}\n"
                   "fix m4 all property/global coefficientFriction peratomtypepair 1 {}\n"
                   "fix m5 all property/global coefficientRollingFriction peratomtypepair 1 {}\n",
                   s.youngs, s.poisson, s.restitution, s.friction, s.rolling);
  d += "pair_style gran model hertz tangential history rolling_friction cdt\npair_coeff * *\n";
  d += "fix gravi all gravity 9.81 vector 0.0 0.0 -1.0\n";
  const std::string wall = "wall/gran model hertz tangential history rolling_friction cdt primitive type 1";
  d += fmt::format("fix w1 all {0} zplane 0.0\nfix w2 all {0} xplane 0.0\nfix w3 all {0} xplane {1}\n"
                   "fix w4 all {0} yplane 0.0\nfix w5 all {0} yplane {1}\n", wall, L);
  d += liggghts_template_fix("pts1", 15485863, c, 1.0, 1);
  d += "fix pdd1 all particledistribution/discrete 15485867 1 pts1 1.0\n";
  d += fmt::format("region ins block 0 {0} 0 {0} 0.002 {1} units box\n", L, s.top);
  d += fmt::format("fix ins all insert/pack seed 32452843 distributiontemplate pdd1 insert_every once overlapcheck yes "
                   "orientation random all_in yes particles_in_region {} region ins ntry_mc 100000\n", s.clumps);
  d += "fix integr all multisphere\ncompute cx all multisphere property xcm\nthermo 5000\n";
  d += fmt::format("timestep {}\nrun {}\nrun {}\n", s.dt, s.pour_steps(), s.settle_steps());
  d += "dump bd all local 1 bodies.txt c_cx[1] c_cx[2] c_cx[3]\nrun 1\n";
  return d;
}

Outcome run_liggghts(const Setup& s, int np, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir / "clump.multisphere");
    for (const auto& sp : s.clump.spheres)
      f << fmt::format("{:.17g} {:.17g} {:.17g} {:.17g}\n", sp.centre.x(), sp.centre.y(), sp.centre.z(), sp.radius);
    std::ofstream(dir / "in.deck") << deck(s);
  }
  const std::string cmd = fmt::format("cd '{}' && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
                                      "mpirun --oversubscribe -np {} liggghts -in in.deck > run.log 2>&1", dir.string(), np);
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error("LIGGGHTS failed; see " + (dir / "run.log").string());
  std::ifstream in(dir / "run.log");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string log = ss.str();
  const std::regex loop(R"(Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms)");
  const std::regex mem(R"(Memory usage per processor = ([0-9.eE+-]+) Mbytes)");
  std::vector<Phase> phases;
  for (auto it = std::sregex_iterator(log.begin(), log.end(), loop); it != std::sregex_iterator(); ++it)
    phases.push_back({std::stod((*it)[1]), std::stol((*it)[2]), std::stoul((*it)[3])});
  if (phases.size() < 2) throw std::runtime_error("no loop times in " + (dir / "run.log").string());
  Outcome o;
  o.pour = phases[0], o.settle = phases[1];
  double mbytes = 0;
  for (auto it = std::sregex_iterator(log.begin(), log.end(), mem); it != std::sregex_iterator(); ++it)
    mbytes = std::max(mbytes, std::stod((*it)[1]));
  o.memory_per_sphere = mbytes * 1048576.0 * np / static_cast<double>(o.settle.spheres);
  std::ifstream bodies(dir / "bodies.txt");
  int nb = 0;
  for (std::string l; std::getline(bodies, l);) {
    std::stringstream row(l);
    double x, y, z;
    if (l.rfind("ITEM", 0) != 0 && (row >> x >> y >> z)) o.bed_height += z, ++nb;
  }
  if (nb > 0) o.bed_height /= nb;
  return o;
}

void print(const char* who, const Outcome& o) {
  std::printf("| %-22s | %7zu | %8.1f | %6.2f | %8.1f | %6.2f | %8.2f | %9.0f | %7.3f |\n", who, o.settle.spheres,
              o.pour.seconds, o.pour.rate() / 1e6, o.settle.seconds, o.settle.rate() / 1e6,
              (o.pour.rate() * o.pour.seconds + o.settle.rate() * o.settle.seconds) / (o.pour.seconds + o.settle.seconds) / 1e6,
              o.memory_per_sphere, o.bed_height * 1e3);
}

double overall(const Outcome& o) {  // sphere-steps per second over the whole run
  return (o.pour.spheres * double(o.pour.steps) + o.settle.spheres * double(o.settle.steps)) / (o.pour.seconds + o.settle.seconds);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_dem_vs_liggghts CLUMP.json [--clumps N] [--pour S] [--settle S] [--ours-only T] [--sort-every K] [--dir D]\n");
    return 2;
  }
  Setup s;
  s.clump = shape::read_clump_file(argv[1]).clump;
  int ours_only = 0;
  std::filesystem::path dir = std::filesystem::temp_directory_path() / "clumpkit-bench-dem";
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--clumps") s.clumps = std::atoi(argv[i + 1]);
    else if (k == "--pour") s.pour = std::atof(argv[i + 1]);
    else if (k == "--settle") s.settle = std::atof(argv[i + 1]);
    else if (k == "--ours-only") ours_only = std::atoi(argv[i + 1]);
    else if (k == "--sort-every") s.sort_every = std::atoi(argv[i + 1]);
    else if (k == "--dir") dir = argv[i + 1];
    else return std::fprintf(stderr, "unknown option %s\n", argv[i]), 2;
  }
  // The box keeps the insertion region's solid fraction near 0.13 whatever the count.
  s.top = std::max(20e-3, 2e-3 + s.clumps * s.clump.union_unit.volume / (0.13 * s.side * s.side));
  std::printf("pour of %d %zu-sphere clumps (%d spheres), box %.0f x %.0f mm, insertion up to %.1f mm; dt %.3g s, "
              "%ld pour + %ld settled steps; E %.3g Pa, e %.2f, mu %.2f, mu_r %.2f (cdt)\n\n",
              s.clumps, s.clump.spheres.size(), s.clumps * static_cast<int>(s.clump.spheres.size()), s.side * 1e3,
              s.side * 1e3, s.top * 1e3, s.dt, s.pour_steps(), s.settle_steps(), s.youngs, s.restitution, s.friction,
              s.rolling);
  try {
    if (ours_only > 0) {
      print("clumpkit", run_ours(s, ours_only));
      return 0;
    }
    std::printf("| run                    | spheres | pour s   | M/s    | settle s | M/s    | all M/s  | bytes/sph | bed mm  |\n"
                "|------------------------|---------|----------|--------|----------|--------|----------|-----------|---------|\n");
    std::fflush(stdout);
    const Outcome l1 = run_liggghts(s, 1, dir / "np1");
    print("LIGGGHTS, 1 process", l1);
    std::fflush(stdout);
    const Outcome l2 = run_liggghts(s, 2, dir / "np2");
    print("LIGGGHTS, 2 processes", l2);
    std::fflush(stdout);
    const Outcome o1 = run_ours(s, 1);
    print("clumpkit, 1 thread", o1);
    std::fflush(stdout);
    const Outcome o2 = run_ours(s, 2);
    print("clumpkit, 2 threads", o2);
    std::printf("\nfinal state bit-identical on 1 and 2 threads: %s; contacts at the end: %zu\n",
                o1.fingerprint == o2.fingerprint ? "yes" : "NO", o1.contacts);
    std::printf("settled phase: ours/LIGGGHTS %.2f (1 thread vs 1 process), %.2f (2 threads vs 2 processes)\n",
                o1.settle.rate() / l1.settle.rate(), o2.settle.rate() / l2.settle.rate());
    std::printf("ratio_1thread=%.2f ratio_2threads=%.2f speedup_2threads=%.2f\n", overall(o1) / overall(l1),
                overall(o2) / overall(l2), overall(o2) / overall(o1));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_dem_vs_liggghts: %s\n", e.what());
    return 1;
  }
  return 0;
}
