// libdem against LIGGGHTS (Debian's liggghts) on identical input: a Hertz impact on a wall and
// a small pour of equal spheres from the same lattice.
#include "clumpkit/dem/step.hpp"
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
