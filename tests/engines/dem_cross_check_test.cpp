// libdem against LIGGGHTS (Debian's liggghts) on identical input: a Hertz impact on a wall and
// a small pour of equal spheres from the same lattice.
#include "clumpkit/dem/engine/insertion.hpp"
#include "clumpkit/dem/liggghts/piling_liggghts.hpp"
#include "clumpkit/dem/engine/step.hpp"
#include "clumpkit/dem/engine/world_measures.hpp"
#include "clumpkit/shape/clump.hpp"
#include "clumpkit/shape/fit_clump.hpp"
#include "clumpkit/shape/mesh_io.hpp"
#include "support/run_command.hpp"
#include "support/test_meshes.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

using namespace clumpkit;
using namespace clumpkit::dem;

namespace {

bool have_liggghts() { return std::system("command -v liggghts >/dev/null 2>&1") == 0; }

int run_liggghts(const std::filesystem::path& dir) {
  return std::system(("cd '" + dir.string() + "' && liggghts -in in.deck > run.log 2>&1").c_str());
}

const char* materials = R"(fix m1 all property/global youngsModulus peratomtype 5e6
fix m2 all property/global poissonsRatio peratomtype 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 1 {0}
fix m4 all property/global coefficientFriction peratomtypepair 1 {1}
pair_style gran model hertz tangential history
pair_coeff * *
)";

std::vector<std::vector<double>> rows(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<double>> out;
  for (std::string l; std::getline(in, l);) {
    if (l.empty() || l[0] == '#') continue;
    std::stringstream ss(l);
    std::vector<double> v;
    for (double x; ss >> x;) v.push_back(x);
    if (!v.empty()) out.push_back(v);
  }
  return out;
}

}  // namespace

TEST(DemCrossCheck, ImpactOnAWallMatchesLiggghts) {
  if (!have_liggghts()) GTEST_SKIP() << "liggghts is not installed (scripts/install-deps installs it)";
  const double r = 1e-3, v0 = 0.5, dt = 1e-6;
  for (double e : {0.3, 0.5, 0.9}) {
    SCOPED_TRACE(e);
    const auto dir = test::scratch_dir() / fmt::format("impact_{}", e);
    std::filesystem::create_directories(dir);
    test::write_text(dir / "in.deck",
                     "atom_style sphere\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\n"
                     "units si\nregion domain block -0.01 0.01 -0.01 0.01 -0.001 0.01 units box\ncreate_box 1 domain\n"
                     "neighbor 0.0002 bin\nneigh_modify delay 0\n" +
                         fmt::format(fmt::runtime(materials), e, 0.0) +
                         fmt::format("create_atoms 1 single 0 0 {} units box\n"
                                     "set atom 1 diameter {} density 2500 vz {}\n"
                                     "fix wall all wall/gran model hertz tangential history primitive type 1 zplane 0.0\n"
                                     "fix integr all nve/sphere\ntimestep {}\nvariable zz equal z[1]\nvariable vv equal vz[1]\n"
                                     "fix out all print 1 \"${{zz}} ${{vv}}\" file traj.txt screen no\nrun 2000\n",
                                     1.001 * r, 2 * r, -v0, dt));
    ASSERT_EQ(run_liggghts(dir), 0);
    const auto traj = rows(dir / "traj.txt");
    ASSERT_GT(traj.size(), 1000u);
    int lig_steps = 0;
    for (const auto& t : traj) lig_steps += t[0] < r;
    const double lig_e = traj.back()[1] / v0;

    World w;
    w.materials = {{{5e6, 0.3}, 2500}};
    set_interaction(w, 0, 0, {e, 0.0, 0});
    w.planes.push_back({{0, 0, 0}, {0, 0, 1}, 0});
    const int b = add_sphere(w, r, 2500, 0, {0, 0, 1.001 * r});
    w.bodies[b].v = {0, 0, -v0};
    w.dt = dt;
    int our_steps = 0;
    for (int k = 0; k < 2000; ++k) {
      step(w);
      our_steps += w.bodies[b].x.z() < r;
    }
    const double our_e = w.bodies[b].v.z() / v0;
    std::printf("e %.1f: restitution clumpkit %.5f, LIGGGHTS %.5f; contact %d vs %d steps\n", e, our_e, lig_e, our_steps, lig_steps);
    EXPECT_NEAR(our_e / lig_e, 1, 0.01) << "clumpkit " << our_e << ", LIGGGHTS " << lig_e;
    EXPECT_NEAR(static_cast<double>(our_steps) / lig_steps, 1, 0.02) << our_steps << " vs " << lig_steps << " steps";
  }
}

TEST(DemCrossCheck, SmallPourSettlesLikeLiggghts) {
  if (!have_liggghts()) GTEST_SKIP() << "liggghts is not installed (scripts/install-deps installs it)";
  // 5 x 5 x 4 spheres (r 1 mm) on a 2.6 mm lattice, nudged sideways, dropped into a 13 mm box.
  const double r = 1e-3, a = 2.6e-3, L = 13e-3, dt = 2e-6, T = 0.3;
  std::vector<Eigen::Vector3d> sites;
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j)
        sites.emplace_back((i + 0.5) * a + 0.1e-3 * ((i + 2 * j + 3 * k) % 3 - 1), (j + 0.5) * a + 0.1e-3 * ((2 * i + j + k) % 3 - 1),
                           1.2 * r + k * a);
  const auto dir = test::scratch_dir() / "pour";
  std::filesystem::create_directories(dir);
  std::string create;
  for (const auto& s : sites) create += fmt::format("create_atoms 1 single {:.9g} {:.9g} {:.9g} units box\n", s.x(), s.y(), s.z());
  test::write_text(dir / "in.deck",
                   "atom_style sphere\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\n"
                   "units si\n" + fmt::format("region domain block 0 {0} 0 {0} 0 0.03 units box\n", L) +
                       "create_box 1 domain\nneighbor 0.0003 bin\nneigh_modify delay 0\n" +
                       fmt::format(fmt::runtime(materials), 0.5, 0.5) + create +
                       "set group all diameter 0.002 density 2500\n"
                       "fix gravi all gravity 9.81 vector 0.0 0.0 -1.0\n"
                       "fix zw all wall/gran model hertz tangential history primitive type 1 zplane 0.0\n" +
                       fmt::format("fix xw1 all wall/gran model hertz tangential history primitive type 1 xplane 0.0\n"
                                   "fix xw2 all wall/gran model hertz tangential history primitive type 1 xplane {0}\n"
                                   "fix yw1 all wall/gran model hertz tangential history primitive type 1 yplane 0.0\n"
                                   "fix yw2 all wall/gran model hertz tangential history primitive type 1 yplane {0}\n",
                                   L) +
                       fmt::format("fix integr all nve/sphere\ntimestep {}\ncompute zc all reduce ave z\n"
                                   "thermo_style custom step ke c_zc\nthermo_modify norm no\nthermo 5000\nrun {}\n",
                                   dt, static_cast<int>(T / dt)));
  ASSERT_EQ(run_liggghts(dir), 0);
  // The last thermo line: step ke mean_z.
  std::ifstream log(dir / "run.log");
  double lig_ke = -1, lig_z = -1;
  for (std::string l; std::getline(log, l);) {
    std::stringstream ss(l);
    long step;
    double ke, z;
    if (ss >> step >> ke >> z && step == static_cast<long>(T / dt)) lig_ke = ke, lig_z = z;
  }
  ASSERT_GT(lig_z, 0) << "no final thermo line in LIGGGHTS' log";

  World w;
  w.materials = {{{5e6, 0.3}, 2500}};
  set_interaction(w, 0, 0, {0.5, 0.5, 0});
  w.gravity = {0, 0, -9.81};
  w.planes = {{{0, 0, 0}, {0, 0, 1}, 0}, {{0, 0, 0}, {1, 0, 0}, 0}, {{L, 0, 0}, {-1, 0, 0}, 0},
              {{0, 0, 0}, {0, 1, 0}, 0}, {{0, L, 0}, {0, -1, 0}, 0}};
  for (const auto& s : sites) add_sphere(w, r, 2500, 0, s);
  w.dt = dt;
  while (w.time < T - 0.5 * dt) step(w);
  double z = 0;
  for (const auto& b : w.bodies) z += b.x.z();
  z /= static_cast<double>(w.bodies.size());
  std::printf("settled mean height: clumpkit %.6g m, LIGGGHTS %.6g m; KE %.3g J vs %.3g J\n", z, lig_z, kinetic_energy(w), lig_ke);
  EXPECT_NEAR(z / lig_z, 1, 0.03) << "settled mean height: clumpkit " << z << " m, LIGGGHTS " << lig_z << " m";
  EXPECT_LT(kinetic_energy(w), 1e-7);
  EXPECT_LT(lig_ke, 1e-7);
}

TEST(DemCrossCheck, ClumpPourSettlesLikeLiggghts) {
  if (!have_liggghts()) GTEST_SKIP() << "liggghts is not installed (scripts/install-deps installs it)";
  // Twenty 9-sphere sesame clumps, inserted at random (each code its own draws, three each) in
  // the same region of a 6 x 6 mm box, settle; the beds' mean centre height is compared.
  const shape::Mesh mesh = shape::load_mesh(test::source_path("meshes/sesame.stl"));
  shape::FitOptions o;
  o.volume_samples = 15000;
  o.surface_samples = 1500;
  shape::Clump c = shape::canonical_clump(shape::fit_clump(mesh, 9, o).spheres);
  c.density = 1161;
  const double L = 6e-3, dt = 3e-6, T = 0.25;
  const int count = 20;
  const auto root = test::scratch_dir();
  const long lig_seeds[] = {32452843, 32452867, 49979687};  // primes, as LIGGGHTS requires
  double lig_z = 0;
  int lig_n = 0;
  for (long seed : lig_seeds) {
  const auto dir = root / fmt::format("clumps_{}", seed);
  std::filesystem::create_directories(dir);
  std::string spheres;
  for (const auto& s : c.spheres) spheres += fmt::format("{:.17g} {:.17g} {:.17g} {:.17g}\n", s.centre.x(), s.centre.y(), s.centre.z(), s.radius);
  test::write_text(dir / "clump.multisphere", spheres);
  std::string walls;
  for (const char* p : {"xplane 0.0", "yplane 0.0", "zplane 0.0"})
    walls += fmt::format("fix w_{0} all wall/gran model hertz tangential history primitive type 1 {1}\n", p[0], p);
  walls += fmt::format("fix w_X all wall/gran model hertz tangential history primitive type 1 xplane {0}\n"
                       "fix w_Y all wall/gran model hertz tangential history primitive type 1 yplane {0}\n", L);
  test::write_text(
      dir / "in.deck",
      "atom_style sphere\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\nunits si\n" +
          fmt::format("region domain block 0 {0} 0 {0} 0 0.02 units box\n", L) +
          "create_box 1 domain\nneighbor 0.0002 bin\nneigh_modify delay 0\n" + fmt::format(fmt::runtime(materials), 0.4, 0.5) +
          "fix gravi all gravity 9.81 vector 0.0 0.0 -1.0\n" + walls +
          liggghts_template_fix("pts1", 15485863, c, 1.0, 1) +
          "fix pdd1 all particledistribution/discrete 15485867 1 pts1 1.0\n" +
          fmt::format("region ins block 0 {0} 0 {0} 0.002 0.018 units box\n", L) +
          fmt::format("fix ins all insert/pack seed {} distributiontemplate pdd1 insert_every once overlapcheck "
                      "yes orientation random all_in yes particles_in_region {} region ins ntry_mc 10000\n", seed, count) +
          "fix integr all multisphere\ncompute cx all multisphere property xcm\n" +
          fmt::format("timestep {}\nrun {}\n", dt, static_cast<int>(T / dt)) +
          "dump bd all local 1 bodies.txt c_cx[1] c_cx[2] c_cx[3]\nrun 1\n");
  ASSERT_EQ(run_liggghts(dir), 0);
  {
    std::ifstream in(dir / "bodies.txt");
    for (std::string l; std::getline(in, l);) {
      if (l.rfind("ITEM", 0) == 0) continue;
      std::stringstream ss(l);
      double x, y, z;
      if (ss >> x >> y >> z) lig_z += z, ++lig_n;
    }
  }
  }
  ASSERT_EQ(lig_n, 3 * 2 * count) << "LIGGGHTS did not insert every clump";  // 3 runs, two dumps of 20 bodies each
  lig_z /= lig_n;

  double z = 0, ke = 0;
  for (std::uint64_t seed : {5, 6, 7}) {
  World w;
  w.materials = {{{5e6, 0.3}, 1161}};
  set_interaction(w, 0, 0, {0.4, 0.5, 0});
  w.gravity = {0, 0, -9.81};
  w.planes = {{{0, 0, 0}, {0, 0, 1}, 0}, {{0, 0, 0}, {1, 0, 0}, 0}, {{L, 0, 0}, {-1, 0, 0}, 0},
              {{0, 0, 0}, {0, 1, 0}, 0}, {{0, L, 0}, {0, -1, 0}, 0}};
  BodyTemplate t;
  for (const auto& s : c.spheres) t.spheres.push_back({s.centre, s.radius});
  t.mass = c.mass();
  t.inertia = c.density * c.principal_moments;
  Insertion how;
  how.lo = {0, 0, 0.002};
  how.hi = {L, L, 0.018};
  how.count = count;
  how.seed = seed;
  ASSERT_EQ(insert_bodies(w, t, how).inserted, count);
  w.dt = dt;
  while (w.time < T - 0.5 * dt) step(w);
  for (const auto& b : w.bodies) z += b.x.z();
  ke = std::max(ke, kinetic_energy(w));
  }
  z /= 3 * count;
  std::printf("clump bed mean centre height over 3 insertions each: clumpkit %.4g mm, LIGGGHTS %.4g mm; KE %.3g J\n",
              z * 1e3, lig_z * 1e3, ke);
  EXPECT_NEAR(z / lig_z, 1, 0.10);  // each code its own random insertions: 10 %
  EXPECT_LT(ke, 1e-8);
}
