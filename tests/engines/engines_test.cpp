// Our exports handed to the real programs (Debian's liggghts, lammps, yade, python3-vtk9):
// what they compute from our files is compared with our union mass properties.
#include "clumpkit/shape/clump_document.hpp"
#include "clumpkit/shape/clump_export.hpp"
#include "clumpkit/shape/fit_clump.hpp"
#include "clumpkit/shape/mesh_io.hpp"
#include "support/run_command.hpp"
#include "support/test_meshes.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

using namespace clumpkit;
using namespace clumpkit::shape;

namespace {

bool have(const std::string& program) {
  return std::system(("command -v " + program + " >/dev/null 2>&1").c_str()) == 0;
}

#define REQUIRE_PROGRAM(p) \
  if (!have(p)) GTEST_SKIP() << p << " is not installed (scripts/install-deps installs it)"

int run_in(const std::filesystem::path& dir, const std::string& cmd) {
  const std::string line = "cd '" + dir.string() + "' && " + cmd + " > run.log 2>&1";
  return std::system(line.c_str());
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The last line of numbers of a LIGGGHTS/LAMMPS `dump local` file.
std::vector<double> last_row(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<double> row;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("ITEM", 0) == 0) continue;
    std::stringstream ss(line);
    std::vector<double> v;
    for (double x; ss >> x;) v.push_back(x);
    if (!v.empty()) row = v;
  }
  return row;
}

// An asymmetric test clump (distinct moments) and the sesame clump, as documents.
ClumpDocument asymmetric() {
  ClumpDocument d;
  d.clump = canonical_clump({{{0, 0, 0}, 1.0e-3}, {{1.2e-3, 0.2e-3, 0}, 0.7e-3}, {{-0.9e-3, 0.5e-3, 0.1e-3}, 0.5e-3},
                             {{0.3e-3, -0.8e-3, 0.3e-3}, 0.45e-3}});
  d.clump.density = 1500;
  return d;
}

ClumpDocument sesame() {
  const Mesh m = load_mesh(test::source_path("meshes/sesame.stl"));
  FitOptions o;
  o.volume_samples = 15000;
  o.surface_samples = 1500;
  ClumpDocument d = make_clump_document(m, fit_clump(m, 15, o).spheres, {2.70e-6, std::nullopt}, {});
  return d;
}

std::filesystem::path exported(const ClumpDocument& d, ExportTarget t, const std::string& name) {
  const auto dir = test::scratch_dir() / name;
  std::filesystem::create_directories(dir);
  ExportOptions o;
  o.name = "clump";
  write_export(export_clump(d, t, o), dir);
  return dir;
}

void expect_rel(double got, double want, double tol, const std::string& what) {
  EXPECT_NEAR(got / want, 1.0, tol) << what << ": engine " << got << ", clumpkit " << want;
}

std::string liggghts_deck(const ClumpDocument& d, bool our_mass, double seconds) {
  const Clump& c = d.clump;
  const auto I = c.inertia();
  std::string mass = our_mass ? fmt::format(" mass {:.17g} inertia_tensor {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} "
                                            "use_density", c.mass(), I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2))
                              : "";
  return fmt::format(R"(atom_style sphere
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
region domain block -0.02 0.02 -0.02 0.02 -0.001 0.03 units box
create_box 1 domain
neighbor 0.0005 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 5e6
fix m2 all property/global poissonsRatio peratomtype 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.3
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
pair_style gran model hertz tangential history
pair_coeff * *
timestep 2e-6
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix floor all wall/gran model hertz tangential history primitive type 1 zplane 0.0
fix pts1 all particletemplate/multisphere 15485863 atom_type 1 density constant {0:.17g} volume_limit 1e-18 nspheres {1} ntry 1000000 spheres file clump.multisphere scale 1.0 type 1{2}
fix pdd1 all particledistribution/discrete 15485867 1 pts1 1.0
region ins block -0.004 0.004 -0.004 0.004 0.006 0.014 units box
fix ins all insert/pack seed 32452843 distributiontemplate pdd1 insert_every once overlapcheck yes orientation random all_in yes particles_in_region 1 region ins ntry_mc 10000
fix integr all multisphere
compute cm all multisphere property masstotal
compute ci all multisphere property inertia
compute cx all multisphere property xcm
compute cv all multisphere property vcm
compute ke all ke/multisphere
thermo_style custom step c_ke
thermo 10000
run 1
dump bd all local 1000 bodies.txt c_cm c_ci[1] c_ci[2] c_ci[3] c_cx[1] c_cx[2] c_cx[3] c_cv[1] c_cv[2] c_cv[3]
run {3}
)",
                     c.density, c.spheres.size(), mass, static_cast<int>(seconds / 2e-6));
}

}  // namespace

TEST(Engines, LiggghtsMonteCarloAgreesWithOurUnion) {
  REQUIRE_PROGRAM("liggghts");
  for (const auto& [name, doc] : {std::pair{"asymmetric", asymmetric()}, std::pair{"sesame", sesame()}}) {
    SCOPED_TRACE(name);
    const auto dir = exported(doc, ExportTarget::liggghts, std::string("lig_mc_") + name);
    test::write_text(dir / "in.deck", liggghts_deck(doc, false, 0.002));
    ASSERT_EQ(run_in(dir, "liggghts -in in.deck"), 0) << slurp(dir / "run.log");
    const auto row = last_row(dir / "bodies.txt");
    ASSERT_GE(row.size(), 4u) << slurp(dir / "run.log");
    // LIGGGHTS' own Monte Carlo (ntry 1e6) on our spheres file: within 0.5 % of our exact union.
    expect_rel(row[0], doc.clump.mass(), 5e-3, "mass");
    std::vector<double> got{row[1], row[2], row[3]};
    std::sort(got.begin(), got.end());
    for (int k = 0; k < 3; ++k) expect_rel(got[k], doc.clump.density * doc.clump.principal_moments[k], 5e-3, "moment");
  }
}

TEST(Engines, LiggghtsTakesOurMassAndTheClumpSettles) {
  REQUIRE_PROGRAM("liggghts");
  const ClumpDocument doc = sesame();
  const auto dir = exported(doc, ExportTarget::liggghts, "lig_settle");
  // The exported snippet's template line, as a user would paste it.
  const std::string snippet = slurp(dir / "clump.liggghts");
  EXPECT_NE(snippet.find("use_density"), std::string::npos);
  test::write_text(dir / "in.deck", liggghts_deck(doc, true, 0.6));
  ASSERT_EQ(run_in(dir, "liggghts -in in.deck"), 0) << slurp(dir / "run.log");
  const auto row = last_row(dir / "bodies.txt");
  ASSERT_GE(row.size(), 10u);
  expect_rel(row[0], doc.clump.mass(), 1e-5, "mass");
  std::vector<double> got{row[1], row[2], row[3]};
  std::sort(got.begin(), got.end());
  for (int k = 0; k < 3; ++k) expect_rel(got[k], doc.clump.density * doc.clump.principal_moments[k], 1e-5, "moment");
  // Settled on the floor: at rest, centre between the smallest sphere radius and the half length.
  const double speed = std::sqrt(row[7] * row[7] + row[8] * row[8] + row[9] * row[9]);
  EXPECT_LT(speed, 1e-3) << "still moving after 0.6 s";
  EXPECT_GT(row[6], 0.8 * doc.clump.min_radius());
  EXPECT_LT(row[6], 2e-3);
}

TEST(Engines, LammpsInfileAndDepositCarryOurMassAndInertia) {
  REQUIRE_PROGRAM("lmp");
  for (const auto& [name, doc] : {std::pair{"asymmetric", asymmetric()}, std::pair{"sesame", sesame()}}) {
    SCOPED_TRACE(name);
    const auto dir = exported(doc, ExportTarget::lammps, std::string("lmp_") + name);
    const auto deck = [](const std::string& rigid) {
      return "units si\natom_style sphere\natom_modify map array\nboundary f f f\nnewton off\ncomm_modify vel yes\n"
             "region box block -0.01 0.01 -0.01 0.01 -0.01 0.01\ncreate_box 1 box\n"
             "fix prop all property/atom mol ghost yes\nmolecule clump clump.mol\n"
             "create_atoms 0 single 0 0 0 mol clump 12345\npair_style granular\n"
             "pair_coeff * * hertz/material 1e7 0.5 0.3 tangential linear_history 0.5 0.5 0.5\n"
             "neigh_modify exclude molecule/intra all\n" + rigid +
             "\ncompute rl all rigid/local rig mass inertiax inertiay inertiaz x y z\n"
             "dump d all local 1 bodies.txt c_rl[1] c_rl[2] c_rl[3] c_rl[4] c_rl[5] c_rl[6] c_rl[7]\n"
             "thermo_style custom step atoms\ntimestep 1e-7\nrun 1\n";
    };
    test::write_text(dir / "in.infile", deck("fix rig all rigid/small molecule infile clump.infile"));
    ASSERT_EQ(run_in(dir, "lmp -in in.infile"), 0) << slurp(dir / "run.log");
    auto row = last_row(dir / "bodies.txt");
    ASSERT_GE(row.size(), 7u) << slurp(dir / "run.log");
    expect_rel(row[0], doc.clump.mass(), 1e-5, "mass");
    std::vector<double> got{row[1], row[2], row[3]};
    std::sort(got.begin(), got.end());
    for (int k = 0; k < 3; ++k) expect_rel(got[k], doc.clump.density * doc.clump.principal_moments[k], 1e-5, "moment");
    // The COM sits where the infile puts it: the insertion point minus the template's geometric centre.
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (const auto& s : doc.clump.spheres) g += s.centre;
    g /= static_cast<double>(doc.clump.spheres.size());
    EXPECT_NEAR(row[4], -g.x(), 1e-9);
    EXPECT_NEAR(row[6], -g.z(), 1e-9);

    // Without the infile LAMMPS recomputes from the atoms: the per-sphere masses we wrote add up
    // to the right mass, but the inertia is the sum over spheres, not the union's (the trap the
    // infile avoids).
    std::filesystem::remove(dir / "bodies.txt");
    test::write_text(dir / "in.plain", deck("fix rig all rigid/small molecule"));
    ASSERT_EQ(run_in(dir, "lmp -in in.plain"), 0) << slurp(dir / "run.log");
    row = last_row(dir / "bodies.txt");
    ASSERT_GE(row.size(), 4u);
    expect_rel(row[0], doc.clump.mass(), 1e-5, "summed mass (from our per-sphere Masses)");
    std::vector<double> summed{row[1], row[2], row[3]};
    std::sort(summed.begin(), summed.end());
    EXPECT_GT(std::abs(summed[0] / (doc.clump.density * doc.clump.principal_moments[0]) - 1), 0.01);

    // fix deposit with the molecule template: LAMMPS takes the header's mass and inertia.
    std::filesystem::remove(dir / "bodies.txt");
    std::string dep = deck("fix rig all rigid/small molecule mol clump\n"
                           "region ins block -0.004 0.004 -0.004 0.004 -0.004 0.004\n"
                           "fix dep all deposit 1 0 1 12345 region ins mol clump rigid rig near 0.001");
    const std::string create = "create_atoms 0 single 0 0 0 mol clump 12345\n";
    dep.replace(dep.find(create), create.size(), "");
    dep.replace(dep.find("run 1"), 5, "run 2");
    test::write_text(dir / "in.deposit", dep);
    ASSERT_EQ(run_in(dir, "lmp -in in.deposit"), 0) << slurp(dir / "run.log");
    row = last_row(dir / "bodies.txt");
    ASSERT_GE(row.size(), 4u) << slurp(dir / "run.log");
    expect_rel(row[0], doc.clump.mass(), 1e-5, "deposit mass");
    std::vector<double> dg{row[1], row[2], row[3]};
    std::sort(dg.begin(), dg.end());
    for (int k = 0; k < 3; ++k) expect_rel(dg[k], doc.clump.density * doc.clump.principal_moments[k], 1e-5, "deposit moment");
  }
}

TEST(Engines, YadeScriptSetsOurMassAndInertia) {
  REQUIRE_PROGRAM("yade");
  for (const auto& [name, doc] : {std::pair{"asymmetric", asymmetric()}, std::pair{"sesame", sesame()}}) {
    SCOPED_TRACE(name);
    const auto dir = exported(doc, ExportTarget::yade, std::string("yade_") + name);
    test::write_text(dir / "run.py",
                     "exec(open('clump_yade.py').read())\ncid = add_clump()\nO.dt = 1e-8\nO.run(5, True)\n"
                     "b = O.bodies[cid]\nprint('CLUMPKIT', b.isClump, b.state.mass, b.state.inertia[0], "
                     "b.state.inertia[1], b.state.inertia[2])\n");
    ASSERT_EQ(run_in(dir, "yade -n -x run.py"), 0) << slurp(dir / "run.log");
    const std::string log = slurp(dir / "run.log");
    const auto at = log.find("CLUMPKIT True ");
    ASSERT_NE(at, std::string::npos) << log;
    std::stringstream ss(log.substr(at + 14));
    double m, i1, i2, i3;
    ss >> m >> i1 >> i2 >> i3;
    expect_rel(m, doc.clump.mass(), 1e-9, "mass");
    expect_rel(i1, doc.clump.density * doc.clump.principal_moments[0], 1e-9, "I1");
    expect_rel(i2, doc.clump.density * doc.clump.principal_moments[1], 1e-9, "I2");
    expect_rel(i3, doc.clump.density * doc.clump.principal_moments[2], 1e-9, "I3");
  }
}

TEST(Engines, VtpReadsBackWithVtk) {
  // Debian's python3 (python3-vtk9 lives there), not whatever python3 comes first on PATH.
  if (std::system("/usr/bin/python3 -c 'import vtk' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "python3-vtk9 is not installed (scripts/install-deps installs it)";
  const ClumpDocument doc = asymmetric();
  const auto dir = exported(doc, ExportTarget::vtp, "vtp");
  std::string expect = "r = [";
  for (const auto& s : doc.clump.spheres) expect += fmt::format("{:.17g}, ", s.radius);
  expect += "]\n";
  test::write_text(dir / "check.py", expect + R"(
import vtk
reader = vtk.vtkXMLPolyDataReader()
reader.SetFileName('clump.vtp')
reader.Update()
pd = reader.GetOutput()
assert pd.GetNumberOfPoints() == len(r), pd.GetNumberOfPoints()
assert pd.GetNumberOfVerts() == len(r)
pt = pd.GetPointData()
rad, cid, sid = pt.GetArray('radius'), pt.GetArray('clump_id'), pt.GetArray('sphere_id')
for i in range(len(r)):
    assert abs(rad.GetValue(i) - r[i]) <= 1e-15 * r[i], (i, rad.GetValue(i), r[i])
    assert cid.GetValue(i) == 0 and sid.GetValue(i) == i
fd = pd.GetFieldData()
assert fd.GetArray('principal_axes').GetNumberOfTuples() == 3
assert fd.GetArray('principal_moments').GetNumberOfTuples() == 3
print('VTP OK')
)");
  ASSERT_EQ(run_in(dir, "/usr/bin/python3 check.py"), 0) << slurp(dir / "run.log");
  EXPECT_NE(slurp(dir / "run.log").find("VTP OK"), std::string::npos);
}
