// Our exports handed to the real programs (Debian's liggghts, lammps, yade, python3-vtk9):
// what they compute from our files is compared with our union mass properties.
#include "clumpkit/shape/clump_document.hpp"
#include "clumpkit/shape/clump_export.hpp"
#include "clumpkit/shape/fit_clump.hpp"
#include "clumpkit/shape/mesh_io.hpp"
#include "support/run_command.hpp"
#include "engines/engine_body.hpp"
#include "support/test_meshes.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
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
ClumpDocument asymmetric() { return test::asymmetric_clump(); }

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
compute co all multisphere property omega
compute ce all multisphere property ex_space
compute cy all multisphere property ey_space
compute cz all multisphere property ez_space
dump bd all local 1000 bodies.txt c_cm c_ci[1] c_ci[2] c_ci[3] c_cx[1] c_cx[2] c_cx[3] c_cv[1] c_cv[2] c_cv[3] c_co[1] c_co[2] c_co[3] c_ce[1] c_ce[2] c_ce[3] c_cy[1] c_cy[2] c_cy[3] c_cz[1] c_cz[2] c_cz[3]
dump_modify bd format "{4}"
dump at all custom 1000 atoms.txt id x y z
dump_modify at sort id format "%d %.17g %.17g %.17g"
run {3}
)",
                     c.density, c.spheres.size(), mass, static_cast<int>(seconds / 2e-6),
                     fmt::format("{}", fmt::join(std::vector<std::string>(22, "%.17g"), " ")));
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
    // What docs/export.md quotes: the Monte Carlo's deviations on this clump.
    std::printf("liggghts monte carlo, %s: mass %+.3f %%, moments %+.3f %+.3f %+.3f %%\n", name, 100 * (row[0] / doc.clump.mass() - 1),
                100 * (got[0] / (doc.clump.density * doc.clump.principal_moments[0]) - 1),
                100 * (got[1] / (doc.clump.density * doc.clump.principal_moments[1]) - 1),
                100 * (got[2] / (doc.clump.density * doc.clump.principal_moments[2]) - 1));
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

// One LAMMPS deck for every path: the body made by `create` (create_atoms, or nothing when fix
// deposit makes it), held by `rigid`, in free fall under fix gravity with no contact, through
// three `run` commands (rigid/small re-initialises its bodies at each unless told not to).
std::string lammps_deck(const std::string& create, const std::string& rigid) {
  return "units si\natom_style sphere\natom_modify map array\nboundary f f f\nnewton off\ncomm_modify vel yes\n"
         "region box block -0.02 0.02 -0.02 0.02 -0.02 0.02\ncreate_box 1 box\n"
         "fix prop all property/atom mol ghost yes\nmolecule clump clump.mol\n" + create +
         "\npair_style granular\npair_coeff * * hertz/material 1e7 0.5 0.3 tangential linear_history 0.5 0.5 0.5\n"
         "neigh_modify exclude molecule/intra all\n" + rigid +
         "\nfix g all gravity 9.81 vector 0 0 -1\n"
         "compute rl all rigid/local rig mass x y z quatw quati quatj quatk inertiax inertiay inertiaz "
         "omegax omegay omegaz\n"
         "thermo_style custom step atoms\ntimestep 1e-5\nrun 2\nrun 1000\n"
         "dump d all local 1 bodies.txt c_rl[1] c_rl[2] c_rl[3] c_rl[4] c_rl[5] c_rl[6] c_rl[7] c_rl[8] c_rl[9] "
         "c_rl[10] c_rl[11] c_rl[12] c_rl[13] c_rl[14]\ndump_modify d format float %.17g\n"
         "dump a all custom 1 atoms.txt id x y z\ndump_modify a sort id format float %.17g\nrun 0\n";
}

// The body LAMMPS holds at the end of the deck in `dir`.
test::EngineBody lammps_body(const std::filesystem::path& dir) {
  test::EngineBody b;
  const auto bodies = test::last_snapshot(dir / "bodies.txt");
  EXPECT_EQ(bodies.size(), 1u) << slurp(dir / "run.log");
  if (bodies.size() != 1 || bodies[0].size() < 14) return b;
  const auto& r = bodies[0];
  b.mass = r[0];
  b.com = {r[1], r[2], r[3]};
  b.axes = test::rotation_of(r[4], r[5], r[6], r[7]);
  b.moments = {r[8], r[9], r[10]};
  b.omega = {r[11], r[12], r[13]};
  for (const auto& a : test::last_snapshot(dir / "atoms.txt")) b.spheres.emplace_back(a[1], a[2], a[3]);
  return b;
}

TEST(Engines, LiggghtsKeepsOurBodyAcrossRunsAndFallsWithoutSpinning) {
  REQUIRE_PROGRAM("liggghts");
  for (const auto& [name, doc] : {std::pair{"asymmetric", asymmetric()}, std::pair{"sesame", sesame()}}) {
    SCOPED_TRACE(name);
    const auto dir = exported(doc, ExportTarget::liggghts, std::string("lig_fall_") + name);
    // Inserted 6 mm above the floor at a random orientation: 0.01 s of free fall, two runs.
    test::write_text(dir / "in.deck", liggghts_deck(doc, true, 0.01));
    ASSERT_EQ(run_in(dir, "liggghts -in in.deck"), 0) << slurp(dir / "run.log");
    const auto rows = test::last_snapshot(dir / "bodies.txt");
    ASSERT_EQ(rows.size(), 1u);
    ASSERT_GE(rows[0].size(), 22u);
    const auto& r = rows[0];
    test::EngineBody b;
    b.mass = r[0];
    b.moments = {r[1], r[2], r[3]};
    b.com = {r[4], r[5], r[6]};
    b.omega = {r[10], r[11], r[12]};
    for (int k = 0; k < 3; ++k) b.axes.col(k) = Eigen::Vector3d(r[13 + 3 * k], r[14 + 3 * k], r[15 + 3 * k]);
    for (const auto& a : test::last_snapshot(dir / "atoms.txt")) b.spheres.emplace_back(a[1], a[2], a[3]);
    test::expect_same_body(doc, b, "liggghts");
    EXPECT_LT(b.omega.norm(), 1e-6) << "spins up in free fall: " << b.omega.transpose();
  }
}

TEST(Engines, LammpsCreateAtomsAndDepositKeepOurBodyAcrossRunsAndFallWithoutSpinning) {
  REQUIRE_PROGRAM("lmp");
  for (const auto& [name, doc] : {std::pair{"asymmetric", asymmetric()}, std::pair{"sesame", sesame()}}) {
    SCOPED_TRACE(name);
    const auto dir = exported(doc, ExportTarget::lammps, std::string("lmp_") + name);
    const std::string snippet = slurp(dir / "clump.lammps");
    // The snippet's two paths, as a user pastes them.
    for (const char* line : {"create_atoms 0 single 0 0 0 mol clump 12345 rotate 0 0 0 1",
                                    "fix rig all rigid/small molecule infile clump.infile reinit no",
                                    "fix rig all rigid/small molecule mol clump reinit no"})
      EXPECT_NE(snippet.find(line), std::string::npos) << line;
    const std::string deposit = "region ins block -0.004 0.004 -0.004 0.004 -0.004 0.004\n"
                                "fix dep all deposit 1 0 1 12345 region ins mol clump rigid rig near 0.001";
    struct Path {
      std::string label, create, rigid;
    };
    const Path exact[] = {
        {"create_atoms + infile", "create_atoms 0 single 0 0 0 mol clump 12345 rotate 0 0 0 1",
         "fix rig all rigid/small molecule infile clump.infile reinit no"},
        {"deposit", "", "fix rig all rigid/small molecule mol clump reinit no\n" + deposit},
    };
    for (const auto& path : exact) {
      std::filesystem::remove(dir / "bodies.txt");
      std::filesystem::remove(dir / "atoms.txt");
      test::write_text(dir / "in.deck", lammps_deck(path.create, path.rigid));
      ASSERT_EQ(run_in(dir, "lmp -in in.deck"), 0) << slurp(dir / "run.log");
      const test::EngineBody b = lammps_body(dir);
      test::expect_same_body(doc, b, "lammps " + path.label);
      // 0.01 s of free fall: our per-sphere masses put gravity through the union COM.
      EXPECT_LT(b.omega.norm(), 1e-6) << path.label << ": spins up in free fall, " << b.omega.transpose();
    }

    // The traps the snippet avoids. rigid/small's default `reinit yes` recomputes the deposited
    // body from its atoms at the next run (overlaps twice); our masses keep its mass and centre.
    std::filesystem::remove(dir / "bodies.txt");
    test::write_text(dir / "in.reinit", lammps_deck("", "fix rig all rigid/small molecule mol clump\n" + deposit));
    ASSERT_EQ(run_in(dir, "lmp -in in.reinit"), 0) << slurp(dir / "run.log");
    test::EngineBody b = lammps_body(dir);
    EXPECT_NEAR(b.mass / doc.clump.mass(), 1, 1e-9);
    std::vector<double> summed{b.moments[0], b.moments[1], b.moments[2]};
    std::sort(summed.begin(), summed.end());
    EXPECT_GT(std::abs(summed[0] / (doc.clump.density * doc.clump.principal_moments[0]) - 1), 0.01)
        << "reinit yes was expected to replace the header's inertia";
    // Without `rotate 0 0 0 1` create_atoms turns the molecule at random: the infile's COM is then
    // no longer where the atoms put it.
    std::filesystem::remove(dir / "bodies.txt");
    std::filesystem::remove(dir / "atoms.txt");
    test::write_text(dir / "in.rotated", lammps_deck("create_atoms 0 single 0 0 0 mol clump 12345",
                                                     "fix rig all rigid/small molecule infile clump.infile reinit no"));
    ASSERT_EQ(run_in(dir, "lmp -in in.rotated"), 0) << slurp(dir / "run.log");
    b = lammps_body(dir);
    const test::Pose pose = test::pose_of(doc.clump.spheres, b.spheres);
    EXPECT_GT((b.com - pose.translation).norm(), 1e-7) << "a random rotation was expected to move the atoms";
  }
}

TEST(Engines, YadeBuildsOurBodyAtTheUnionCentreOfMass) {
  REQUIRE_PROGRAM("yade");
  for (const auto& [name, doc] : {std::pair{"asymmetric", asymmetric()}, std::pair{"sesame", sesame()}}) {
    SCOPED_TRACE(name);
    const auto dir = exported(doc, ExportTarget::yade, std::string("yade_") + name);
    // Two clumps at arbitrary points, free fall with a contact engine, two O.run calls.
    test::write_text(dir / "run.py", R"(exec(open('clump_yade.py').read())
cid = add_clump(Vector3(0.01, -0.02, 0.03))
other = add_clump(Vector3(0.05, 0.0, 0.0))
O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()]),
             InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                             [Law2_ScGeom_FrictPhys_CundallStrack()]),
             NewtonIntegrator(gravity=(0, 0, -9.81), damping=0)]
O.dt = 1e-5
O.run(500, True)
O.run(500, True)
b = O.bodies[cid]
R = b.state.ori.toRotationMatrix()
print('CLUMPKIT', b.isClump, repr(b.state.mass), *[repr(x) for x in b.state.pos],
      *[repr(R[i, j]) for i in range(3) for j in range(3)], *[repr(x) for x in b.state.inertia],
      *[repr(x) for x in b.state.angVel])
for i in sorted(b.shape.members):
    print('MEMBER', *[repr(x) for x in O.bodies[i].state.pos])
print('MATERIALS', len(O.materials))
)");
    ASSERT_EQ(run_in(dir, "yade -n -x run.py"), 0) << slurp(dir / "run.log");
    const std::string log = slurp(dir / "run.log");
    const auto at = log.find("CLUMPKIT True ");
    ASSERT_NE(at, std::string::npos) << log;
    std::stringstream ss(log.substr(at + 14));
    test::EngineBody b;
    ss >> b.mass >> b.com.x() >> b.com.y() >> b.com.z();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) ss >> b.axes(i, j);
    ss >> b.moments.x() >> b.moments.y() >> b.moments.z() >> b.omega.x() >> b.omega.y() >> b.omega.z();
    for (auto p = log.find("MEMBER "); p != std::string::npos; p = log.find("MEMBER ", p + 1)) {
      std::stringstream ms(log.substr(p + 7));
      Eigen::Vector3d x;
      ms >> x.x() >> x.y() >> x.z();
      b.spheres.push_back(x);
    }
    // One material per sphere, shared by both clumps (plus Yade's default).
    EXPECT_NE(log.find(fmt::format("MATERIALS {}", doc.clump.spheres.size() + 1)), std::string::npos) << log;
    EXPECT_LT(b.omega.norm(), 1e-9);
    const ExportResult r = export_clump(doc, ExportTarget::yade, {});
    const bool axes_warned = std::any_of(r.warnings.begin(), r.warnings.end(),
                                         [](const std::string& w) { return w.find("principal axes") != std::string::npos; });
    if (!axes_warned) {
      test::expect_same_body(doc, b, "yade");
    } else {
      // Four spheres cannot carry the axes with positive masses: said, and the centre still exact.
      EXPECT_EQ(name, std::string("asymmetric"));
      const test::Pose pose = test::pose_of(doc.clump.spheres, b.spheres);
      EXPECT_NEAR(b.mass / doc.clump.mass(), 1, 1e-12);
      EXPECT_LT((b.com - pose.translation).norm(), 1e-12);
    }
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

// PyChrono is not a Debian package: the exported script is run by Python against stand-in
// `pychrono` modules of Chrono 9 and of Chrono 8 that hold only the names that version has and
// refuse, as SWIG does, an argument of another type (a list where a ChVector3d belongs, a number
// where a shape belongs: TypeError). They record what the script builds: a ChBody with the exact
// mass and principal moments, and per sphere one collision and one visual sphere at its
// body-frame position, so that the body origin is the union's centre of mass.
TEST(Engines, ChronoScriptBuildsAChBodyOfOurSpheresMassAndInertiaInChrono9And8) {
  if (std::system("/usr/bin/python3 -c 'pass' >/dev/null 2>&1") != 0) GTEST_SKIP() << "no /usr/bin/python3";
  const ClumpDocument doc = asymmetric();
  const auto dir = exported(doc, ExportTarget::chrono, "chrono");
  const std::string common = R"(
def number(x, what):
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        raise TypeError(what + ': a number expected, got ' + type(x).__name__)
    return float(x)
def instance(x, kind, what):
    if not isinstance(x, kind):
        raise TypeError(what + ': ' + kind.__name__ + ' expected, got ' + type(x).__name__)
    return x
calls = []
)";
  const std::string chrono9 = common + R"(
class ChVector3d:
    def __init__(self, x, y, z): self.v = (number(x, 'ChVector3d'), number(y, 'ChVector3d'), number(z, 'ChVector3d'))
class ChFramed:
    def __init__(self, pos): self.pos = instance(pos, ChVector3d, 'ChFramed').v
class ChContactMaterialNSC: pass
class ChCollisionShapeSphere:
    def __init__(self, material, radius):
        instance(material, ChContactMaterialNSC, 'ChCollisionShapeSphere')
        self.r = number(radius, 'ChCollisionShapeSphere')
class ChVisualShapeSphere:
    def __init__(self, radius): self.r = number(radius, 'ChVisualShapeSphere')
class ChBody:
    def SetMass(self, m): calls.append(('mass', number(m, 'SetMass')))
    def SetInertiaXX(self, v): calls.append(('inertia_xx',) + instance(v, ChVector3d, 'SetInertiaXX').v)
    def SetInertiaXY(self, v): calls.append(('inertia_xy',) + instance(v, ChVector3d, 'SetInertiaXY').v)
    def AddCollisionShape(self, shape, frame):
        calls.append(('collision',) + instance(frame, ChFramed, 'AddCollisionShape').pos + (instance(shape, ChCollisionShapeSphere, 'AddCollisionShape').r,))
    def AddVisualShape(self, shape, frame):
        calls.append(('visual',) + instance(frame, ChFramed, 'AddVisualShape').pos + (instance(shape, ChVisualShapeSphere, 'AddVisualShape').r,))
    def EnableCollision(self, on): calls.append(('collide', instance(on, bool, 'EnableCollision')))
material = ChContactMaterialNSC()
)";
  const std::string chrono8 = common + R"(
class ChVectorD:
    def __init__(self, x, y, z): self.v = (number(x, 'ChVectorD'), number(y, 'ChVectorD'), number(z, 'ChVectorD'))
class ChFrameD:
    def __init__(self, pos): self.pos = instance(pos, ChVectorD, 'ChFrameD').v
class ChMaterialSurfaceNSC: pass
class ChSphereShape:
    def __init__(self, radius): self.r = number(radius, 'ChSphereShape')
class ChCollisionModel:
    def ClearModel(self): calls.append(('clear',))
    def AddSphere(self, material, radius, pos):
        instance(material, ChMaterialSurfaceNSC, 'AddSphere')
        calls.append(('collision',) + instance(pos, ChVectorD, 'AddSphere').v + (number(radius, 'AddSphere'),))
    def BuildModel(self): calls.append(('build',))
class ChBody:
    def __init__(self): self.model = ChCollisionModel()
    def GetCollisionModel(self): return self.model
    def SetMass(self, m): calls.append(('mass', number(m, 'SetMass')))
    def SetInertiaXX(self, v): calls.append(('inertia_xx',) + instance(v, ChVectorD, 'SetInertiaXX').v)
    def SetInertiaXY(self, v): calls.append(('inertia_xy',) + instance(v, ChVectorD, 'SetInertiaXY').v)
    def AddVisualShape(self, shape, frame):
        calls.append(('visual',) + instance(frame, ChFrameD, 'AddVisualShape').pos + (instance(shape, ChSphereShape, 'AddVisualShape').r,))
    def SetCollide(self, on): calls.append(('collide', instance(on, bool, 'SetCollide')))
material = ChMaterialSurfaceNSC()
)";
  for (const auto& [version, stub] : {std::pair{"Chrono 9", chrono9}, std::pair{"Chrono 8", chrono8}}) {
    SCOPED_TRACE(version);
    std::filesystem::create_directories(dir / "stub" / "pychrono");
    test::write_text(dir / "stub" / "pychrono" / "__init__.py", stub);
    test::write_text(dir / "check.py", R"(import json, sys
sys.path.insert(0, 'stub')
import pychrono
exec(open('clump_chrono.py').read())
make_clump(pychrono.material)
for call in pychrono.calls:
    print('CALL', json.dumps(call))
)");
    ASSERT_EQ(run_in(dir, "/usr/bin/python3 check.py"), 0) << slurp(dir / "run.log");
    std::vector<std::string> kinds;
    std::vector<std::vector<double>> values;
    std::stringstream log(slurp(dir / "run.log"));
    for (std::string line; std::getline(log, line);) {
      if (line.rfind("CALL [\"", 0) != 0) continue;
      const auto end = line.find('"', 7);
      kinds.push_back(line.substr(7, end - 7));
      std::string rest = line.substr(end + 1);
      for (char& ch : rest)
        if (ch == '[' || ch == ']' || ch == ',') ch = ' ';
      std::stringstream ss(rest);
      std::vector<double> v;
      for (std::string w; ss >> w;) v.push_back(w == "true" ? 1.0 : w == "false" ? 0.0 : std::stod(w));
      values.push_back(v);
    }
    const std::size_t n = doc.clump.spheres.size();
    const bool eight = std::string(version) == "Chrono 8";
    // The calls in order: mass, moments, products, [clear], per sphere collision then visual, [build], collide.
    std::vector<std::string> expected{"mass", "inertia_xx", "inertia_xy"};
    if (eight) expected.push_back("clear");
    for (std::size_t i = 0; i < n; ++i) expected.insert(expected.end(), {"collision", "visual"});
    if (eight) expected.push_back("build");
    expected.push_back("collide");
    ASSERT_EQ(kinds, expected);
    EXPECT_NEAR(values[0].at(0) / doc.clump.mass(), 1, 1e-15);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(values[1].at(static_cast<std::size_t>(k)) / (doc.clump.density * doc.clump.principal_moments[k]), 1, 1e-15);
    EXPECT_EQ(values[2], (std::vector<double>{0, 0, 0}));
    std::size_t at = eight ? 4 : 3;
    for (std::size_t i = 0; i < n; ++i, at += 2) {
      const Sphere& s = doc.clump.spheres[i];
      const std::vector<double> sphere{s.centre.x(), s.centre.y(), s.centre.z(), s.radius};
      EXPECT_EQ(values[at], sphere) << "collision sphere " << i;
      EXPECT_EQ(values[at + 1], sphere) << "visual sphere " << i;
    }
    EXPECT_EQ(values.back(), (std::vector<double>{1}));
  }
}
