#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump_export.hpp"
#include "clumpkit/shape/clump_import.hpp"
#include "clumpkit/shape/mesh_health.hpp"
#include "clumpkit/shape/mesh_io.hpp"
#include "clumpkit/shape/mesh_properties.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

using namespace clumpkit;
using namespace clumpkit::shape;

namespace {

ClumpDocument reference() {
  // The three-sphere reference body of clump-metrics.md at density 1 (V 1.352979,
  // I_axis 0.144949, I_perp 0.506860), scaled to millimetres.
  ClumpDocument d;
  d.clump = canonical_clump({{{0, 0, 0}, 0.5e-3}, {{0.6e-3, 0, 0}, 0.5e-3}, {{1.2e-3, 0, 0}, 0.5e-3}});
  d.clump.density = 1;
  return d;
}

const std::string& file(const ExportResult& r, const std::string& name) {
  for (const auto& f : r.files)
    if (f.name == name) return f.contents;
  throw std::runtime_error("no file " + name);
}

// The numbers after `keyword` on the line that contains it.
std::vector<double> after(const std::string& text, const std::string& keyword, int count) {
  const auto at = text.find(keyword);
  EXPECT_NE(at, std::string::npos) << keyword;
  if (at == std::string::npos) return std::vector<double>(count, NAN);
  std::stringstream ss(text.substr(at + keyword.size()));
  std::vector<double> v;
  double x;
  while (static_cast<int>(v.size()) < count && ss >> x) v.push_back(x);
  v.resize(count, NAN);  // a missing number fails the comparison instead of reading past the end
  return v;
}

}  // namespace

TEST(ClumpExport, EveryTargetWritesFilesThatStateUnits) {
  for (ExportTarget t : all_export_targets()) {
    SCOPED_TRACE(to_string(t));
    const ExportResult r = export_clump(reference(), t, {});
    ASSERT_FALSE(r.files.empty());
    bool says_units = false;
    for (const auto& f : r.files) says_units = says_units || f.contents.find("units") != std::string::npos;
    EXPECT_TRUE(says_units);
  }
}

TEST(ClumpExport, LiggghtsTensorOrderAndExactMass) {
  ClumpDocument d = reference();
  d.clump.density = 2500;
  const ExportResult r = export_clump(d, ExportTarget::liggghts, {});
  const std::string& s = file(r, "clump.liggghts");
  const auto m = after(s, "    mass ", 1);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_NEAR(m[0] / (2500 * 1.352979e-9), 1, 1e-6);
  const auto I = after(s, "inertia_tensor ", 6);  // Ixx Ixy Ixz Iyy Iyz Izz
  ASSERT_EQ(I.size(), 6u);
  EXPECT_NEAR(I[0] / (2500 * 0.144949e-15), 1, 1e-5);
  EXPECT_NEAR(I[3] / (2500 * 0.506860e-15), 1, 1e-5);
  EXPECT_NEAR(I[5] / (2500 * 0.506860e-15), 1, 1e-5);
  EXPECT_EQ(I[1], 0);
  EXPECT_NE(s.find("use_density"), std::string::npos);
}

TEST(ClumpExport, LammpsHeaderOrderAndMassesAddUp) {
  const ExportResult r = export_clump(reference(), ExportTarget::lammps, {});
  const std::string& mol = file(r, "clump.mol");
  const auto I = after(mol, "com\n", 6);  // Ixx Iyy Izz Ixy Ixz Iyz, then "inertia"
  EXPECT_NEAR(I[0] / 0.144949e-15, 1, 1e-5);
  EXPECT_NEAR(I[1] / 0.506860e-15, 1, 1e-5);
  const auto at = mol.find("Masses\n\n");
  ASSERT_NE(at, std::string::npos);
  std::stringstream ss(mol.substr(at + 8));
  double sum = 0, id, m;
  while (ss >> id >> m) sum += m;
  EXPECT_NEAR(sum / 1.352979e-9, 1, 1e-6);
}

TEST(ClumpExport, UnitDensityAndPerUnitMassConventions) {
  ClumpDocument d = reference();
  d.clump.density = 1200;
  // PFC: volume and inertia at unit density.
  const ExportResult pr = export_clump(d, ExportTarget::pfc, {});
  const std::string& pfc = file(pr, "clump_pfc.p3dat");
  const std::string command = pfc.substr(pfc.find("clump template create"));
  EXPECT_NEAR(after(command, " volume ", 1)[0] / 1.352979e-9, 1, 1e-6);
  EXPECT_NEAR(after(command, " inertia ", 1)[0] / 0.144949e-15, 1, 1e-5);
  // Kratos: principal inertia per unit mass, one per line (its reader takes the first value of
  // each of the three lines after the keyword).
  const ExportResult kr = export_clump(d, ExportTarget::kratos, {});
  const std::string& clu = file(kr, "clump.clu");
  const std::string block = clu.substr(clu.find("Inertia per unit mass\n") + 22);
  std::stringstream lines(block);
  std::vector<double> per_line;
  for (std::string l; std::getline(lines, l) && per_line.size() < 3;) per_line.push_back(std::stod(l));
  ASSERT_EQ(per_line.size(), 3u);
  EXPECT_NEAR(per_line[0] / (0.144949 / 1.352979 * 1e-6), 1, 1e-5);
  EXPECT_NEAR(per_line[1] / (0.506860 / 1.352979 * 1e-6), 1, 1e-5);
  EXPECT_NEAR(per_line[2] / (0.506860 / 1.352979 * 1e-6), 1, 1e-5);
}

TEST(ClumpExport, ScaleLaws) {
  const double s = 2;
  ExportOptions o;
  o.scale = s;
  const ExportResult yr = export_clump(reference(), ExportTarget::yade, o);
  const std::string& y = file(yr, "clump_yade.py");
  EXPECT_NEAR(after(y, "state.mass = ", 1)[0] / (1.352979e-9 * s * s * s), 1, 1e-6);  // m ~ s^3
  const auto I = after(y, "clump_moments = (", 1);
  EXPECT_NEAR(I[0] / (0.144949e-15 * std::pow(s, 5)), 1, 1e-5);  // I ~ s^5
}

TEST(ClumpExport, RoundTripThroughImport) {
  const auto dir = test::scratch_dir();
  const ClumpDocument d = reference();
  const std::pair<ExportTarget, std::pair<std::string, ImportFormat>> cases[] = {
      {ExportTarget::csv, {"clump.csv", ImportFormat::csv}},
      {ExportTarget::liggghts, {"clump.multisphere", ImportFormat::liggghts}},
      {ExportTarget::yade, {"clump_yade.txt", ImportFormat::yade}},
      {ExportTarget::lammps, {"clump.mol", ImportFormat::lammps}}};
  for (const auto& [target, f] : cases) {
    SCOPED_TRACE(to_string(target));
    write_export(export_clump(d, target, {}), dir);
    const auto back = import_spheres(dir / f.first, f.second, LengthUnit::m).spheres;
    ASSERT_EQ(back.size(), d.clump.spheres.size());
    for (std::size_t i = 0; i < back.size(); ++i) {
      EXPECT_LT((back[i].centre - d.clump.spheres[i].centre).norm(), 1e-18);
      EXPECT_NEAR(back[i].radius, d.clump.spheres[i].radius, 1e-18);
    }
  }
}

TEST(ClumpExport, UnionSurfaceIsAClosedSolidOfTheUnionVolume) {
  const ExportResult r = export_clump(reference(), ExportTarget::stl, {});
  const auto dir = test::scratch_dir();
  write_export(r, dir);
  const auto* f = &r.files.front();
  Mesh m = shape::load_mesh(dir / f->name, LengthUnit::m);
  EXPECT_TRUE(mesh_health(m).closed_solid());
  EXPECT_NEAR(mesh_properties(m).volume / 1.352979e-9, 1, 0.02);  // alpha wrap: slightly outside
}

// The union surface in mm and in the source mesh's frame lays over the seed mesh: its centroid is
// the union's centroid of the spheres as they were given (mesh frame), not the body frame's origin.
TEST(ClumpExport, UnionSurfaceInMillimetresAndTheMeshFrameLaysOverTheSource) {
  const std::vector<Sphere> given = {{{0, 0, 0}, 1.0e-3}, {{1.2e-3, 0.2e-3, 0}, 0.7e-3},
                                     {{-0.9e-3, 0.5e-3, 0.1e-3}, 0.5e-3}, {{0.3e-3, -0.8e-3, 0.3e-3}, 0.45e-3}};
  ClumpDocument d;
  d.clump = canonical_clump(given);
  ASSERT_GT(d.clump.translation.norm(), 1e-5);  // the body frame is not the mesh frame
  const Eigen::Vector3d centroid = union_properties(given).centroid;
  const auto dir = test::scratch_dir();
  ExportOptions o;
  o.surface_unit = LengthUnit::mm;
  o.surface_in_mesh_frame = true;
  write_export(export_clump(d, ExportTarget::stl, o), dir);
  const Mesh mm = shape::load_mesh(dir / "clump_union.stl", LengthUnit::mm);
  EXPECT_LT((mesh_properties(mm).centroid - centroid).norm(), 0.01 * 1e-3) << mesh_properties(mm).centroid.transpose();
  EXPECT_NEAR(mesh_properties(mm).volume / d.clump.union_unit.volume, 1, 0.02);
  write_export(export_clump(d, ExportTarget::stl, {}), dir / "body");  // the default: m, body frame
  const Mesh body = shape::load_mesh(dir / "body" / "clump_union.stl", LengthUnit::m);
  EXPECT_LT(mesh_properties(body).centroid.norm(), 0.01 * 1e-3);
  o.scale = 2;
  EXPECT_THROW(export_clump(d, ExportTarget::stl, o), Error);  // the mesh frame is the clump at its own size
}

TEST(ClumpExport, BadOptions) {
  ExportOptions o;
  o.scale = 0;
  EXPECT_THROW(export_clump(reference(), ExportTarget::csv, o), Error);
  o.scale = 1;
  o.density = -5;
  EXPECT_THROW(export_clump(reference(), ExportTarget::csv, o), Error);
  EXPECT_THROW(parse_export_target("rocky"), Error);
}

TEST(ClumpImport, BadFiles) {
  const auto dir = test::scratch_dir();
  test::write_text(dir / "a.txt", "0 0 0 0.001\n0 0 abc 0.001\n");
  EXPECT_THROW(import_spheres(dir / "a.txt", ImportFormat::liggghts), Error);
  test::write_text(dir / "b.txt", "0 0 0 -0.001\n");
  EXPECT_THROW(import_spheres(dir / "b.txt", ImportFormat::liggghts), Error);
  test::write_text(dir / "c.txt", "0 0 0 0.001 0\n1 0 0 0.001 1\n");
  try {
    import_spheres(dir / "c.txt", ImportFormat::yade);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("more than one clump"), std::string::npos);
  }
  test::write_text(dir / "d.csv", "x,y,z,r\n");
  EXPECT_THROW(import_spheres(dir / "d.csv", ImportFormat::csv), Error);
  EXPECT_THROW(import_spheres(dir / "missing.csv", ImportFormat::csv), Error);
  EXPECT_THROW(parse_import_format("edem"), Error);
}
