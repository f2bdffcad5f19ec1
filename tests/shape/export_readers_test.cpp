// The files for the codes not installed here (Kratos, MercuryDPM, DEM-Engine, PFC), read the way
// each code's reader reads them (docs/export.md names the readers), must give back our mass,
// centre of mass and inertia: the spheres read back are centred on the union COM and lie along
// its principal axes, and the mass properties each code takes from the file are ours.
#include "clumpkit/shape/clump_export.hpp"
#include "clumpkit/shape/sphere_union.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <sstream>

using namespace clumpkit;
using namespace clumpkit::shape;

namespace {

ClumpDocument asymmetric() { return test::asymmetric_clump(); }

std::string file(const ExportResult& r, const std::string& name) {
  for (const auto& f : r.files)
    if (f.name == name) return f.contents;
  ADD_FAILURE() << "no file " << name;
  return "";
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string x; std::getline(ss, x, sep);) out.push_back(x);
  return out;
}

// The spheres read back form our clump in its body frame: their union's centroid is at the origin
// and its inertia is diagonal with our principal moments (unit density), within `rel` (the union
// quadrature recomputed on the read spheres agrees with the document's to ~1e-8).
void expect_body_frame(const ClumpDocument& d, const std::vector<Sphere>& read, double rel, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_EQ(read.size(), d.clump.spheres.size());
  const UnionProperties u = union_properties(read);
  const double r_eq = std::cbrt(3 * d.clump.union_unit.volume / (4 * std::numbers::pi));
  EXPECT_LT(u.centroid.norm() / r_eq, rel) << "centroid " << u.centroid.transpose();
  const double scale = u.inertia.trace();
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(u.inertia(a, a) / d.clump.principal_moments[a], 1, rel) << "moment " << a;
    for (int b = a + 1; b < 3; ++b) EXPECT_LT(std::abs(u.inertia(a, b)) / scale, rel) << "product " << a << b;
  }
}

}  // namespace

// Kratos DEMApplication, python_scripts/cluster_file_reader.py (ReadClusterFile): lines starting
// with "//" are skipped everywhere; a block is found by its first line; "Name", "Size", "Volume"
// and "Particle_center_and_diameter" take the next line; the centres are shifted by that centre;
// "Inertia per unit mass" takes the first value of each of the next three lines. Kratos then sets
// the mass density x Volume and the moments mass x inertia per unit mass.
TEST(ExportReaders, KratosClusterFileReadsAsItsReaderReadsIt) {
  const ClumpDocument d = asymmetric();
  const auto lines = lines_of(file(export_clump(d, ExportTarget::kratos, {}), "clump.clu"));
  std::size_t i = 0;
  const auto next = [&]() {
    while (++i < lines.size() && lines[i].rfind("//", 0) == 0) {
    }
    return i < lines.size() ? split(lines[i], ' ') : std::vector<std::string>{};
  };
  std::string name;
  std::vector<Sphere> spheres;
  Eigen::Vector3d centre(NAN, NAN, NAN);
  double volume = NAN, size = NAN;
  std::vector<double> per_mass;
  for (i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    if (l.rfind("//", 0) == 0) continue;
    if (l.rfind("Name", 0) == 0) name = next().at(0);
    if (l.rfind("Begin centers_and_radii", 0) == 0) {
      for (auto f = next(); !f.empty() && f[0] != "End"; f = next())
        spheres.push_back({{std::stod(f[0]), std::stod(f[1]), std::stod(f[2])}, std::stod(f[3])});
    }
    if (l.rfind("Particle_center_and_diameter", 0) == 0) {
      const auto f = next();
      centre = {std::stod(f[0]), std::stod(f[1]), std::stod(f[2])};
    }
    if (l.rfind("Size", 0) == 0) size = std::stod(next().at(0));
    if (l.rfind("Volume", 0) == 0) volume = std::stod(next().at(0));
    if (l.rfind("Inertia per unit mass", 0) == 0)
      for (int k = 0; k < 3; ++k) per_mass.push_back(std::stod(next().at(0)));
  }
  EXPECT_EQ(name, "clump");
  for (auto& s : spheres) s.centre -= centre;
  expect_body_frame(d, spheres, 1e-6, "kratos");
  const double mass = d.clump.density * volume;
  EXPECT_NEAR(mass / d.clump.mass(), 1, 1e-12);
  EXPECT_NEAR(size / std::cbrt(6 * d.clump.union_unit.volume / std::numbers::pi), 1, 1e-12);
  ASSERT_EQ(per_mass.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(mass * per_mass[k] / (d.clump.density * d.clump.principal_moments[k]), 1, 1e-12);
}

// MercuryDPM, Drivers/Clump/ClumpHeaders/ClumpInput.h (LoadPebbles, LoadMass, LoadTOI, LoadPD):
// each line of Clump/Clump.txt split at commas into x, y, z, r; the first token of
// Inertia/Mass.txt; TOI.txt and PD.txt three comma-separated values a line, nine in all; every
// number through std::stof (float). The stock drivers (Drivers/Clump/Single/Single.cpp) pass the
// mass and TOI to setClumpMass and setInitInertia unscaled: they must be the physical values.
TEST(ExportReaders, MercuryDpmClumpFolderReadsAsClumpInputReadsIt) {
  const ClumpDocument d = asymmetric();
  const ExportResult r = export_clump(d, ExportTarget::mercurydpm, {});
  std::vector<Sphere> pebbles;
  for (const auto& l : lines_of(file(r, "clump_mercurydpm/Clump/Clump.txt"))) {
    const auto v = split(l, ',');
    pebbles.push_back({{std::stof(v[0]), std::stof(v[1]), std::stof(v[2])}, std::stof(v[3])});
  }
  std::stringstream mass_file(file(r, "clump_mercurydpm/Inertia/Mass.txt"));
  std::string mass_token;
  mass_file >> mass_token;
  const double mass = std::stof(mass_token);
  std::vector<double> toi, pd;
  for (const auto& l : lines_of(file(r, "clump_mercurydpm/Inertia/TOI.txt")))
    for (const auto& x : split(l, ',')) toi.push_back(std::stof(x));
  for (const auto& l : lines_of(file(r, "clump_mercurydpm/Inertia/PD.txt")))
    for (const auto& x : split(l, ',')) pd.push_back(std::stof(x));
  expect_body_frame(d, pebbles, 1e-6, "mercurydpm pebbles (float)");
  EXPECT_NEAR(mass / d.clump.mass(), 1, 1e-6);
  ASSERT_EQ(toi.size(), 9u);
  ASSERT_EQ(pd.size(), 9u);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      if (a == b) {
        EXPECT_NEAR(toi[3 * a + b] / (d.clump.density * d.clump.principal_moments[a]), 1, 1e-6);
      } else {
        EXPECT_EQ(toi[3 * a + b], 0);
      }
      EXPECT_EQ(pd[3 * a + b], a == b ? 1 : 0);
    }
  const std::string readme = file(r, "clump_mercurydpm/README.txt");
  EXPECT_NE(readme.find("Tools/MClump/Clumps/clump/"), std::string::npos);
  EXPECT_NE(readme.find("Tools/MClump/clumps/clump/ and rename those four"), std::string::npos);  // ClumpIO.h's layout
}

// Chrono DEM-Engine, DEMSolver::LoadClumpType(mass, moi, filename, material): the CSV's columns
// found by their header names x, y, z, r; the mass and the principal moments are the arguments.
TEST(ExportReaders, DemEngineCsvReadsByItsColumnNames) {
  const ClumpDocument d = asymmetric();
  const ExportResult r = export_clump(d, ExportTarget::demengine, {});
  const auto lines = lines_of(file(r, "clump_demengine.csv"));
  ASSERT_FALSE(lines.empty());
  std::map<std::string, std::size_t> column;
  const auto head = split(lines[0], ',');
  for (std::size_t k = 0; k < head.size(); ++k) column[head[k]] = k;
  for (const char* c : {"x", "y", "z", "r"}) ASSERT_TRUE(column.count(c)) << "no column " << c;
  std::vector<Sphere> spheres;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto v = split(lines[i], ',');
    spheres.push_back({{std::stod(v[column["x"]]), std::stod(v[column["y"]]), std::stod(v[column["z"]])},
                       std::stod(v[column["r"]])});
  }
  expect_body_frame(d, spheres, 1e-6, "demengine");
  const std::string cpp = file(r, "clump_demengine.cpp");
  const auto at = cpp.find("LoadClumpType(");
  ASSERT_NE(at, std::string::npos);
  std::string args = cpp.substr(at + 14);
  for (char& ch : args)
    if (ch == ',' || ch == '(' || ch == ')') ch = ' ';
  std::stringstream ss(args);
  std::string make;
  double mass = 0, i1 = 0, i2 = 0, i3 = 0;
  ss >> mass >> make >> i1 >> i2 >> i3;
  EXPECT_EQ(make, "make_float3");
  EXPECT_NEAR(mass / d.clump.mass(), 1, 1e-12);
  EXPECT_NEAR(i1 / (d.clump.density * d.clump.principal_moments[0]), 1, 1e-12);
  EXPECT_NEAR(i2 / (d.clump.density * d.clump.principal_moments[1]), 1, 1e-12);
  EXPECT_NEAR(i3 / (d.clump.density * d.clump.principal_moments[2]), 1, 1e-12);
}

// Itasca PFC, `clump template create name N pebbles K r x y z ... volume V inertia I11 I22 I33 I12
// I13 I23` (PFC 6/7 command reference; `&` continues a line, `;` starts a comment): a template at
// unit density, the clump's density given when it is placed.
TEST(ExportReaders, PfcTemplateCommandParsesToOurUnitDensityValues) {
  const ClumpDocument d = asymmetric();
  std::string command;
  for (const auto& l : lines_of(file(export_clump(d, ExportTarget::pfc, {}), "clump_pfc.p3dat"))) {
    const std::string code = l.substr(0, l.find(';'));
    if (code.find("clump template create") == std::string::npos && command.empty()) continue;
    command += code.substr(0, code.find('&')) + " ";
    if (code.find('&') == std::string::npos) break;
  }
  std::stringstream ss(command);
  std::vector<std::string> t;
  for (std::string w; ss >> w;) t.push_back(w);
  ASSERT_GE(t.size(), 7u);
  EXPECT_EQ(t[0] + t[1] + t[2], "clumptemplatecreate");
  const auto find = [&](const std::string& key) {
    const auto it = std::find(t.begin(), t.end(), key);
    EXPECT_NE(it, t.end()) << key;
    return static_cast<std::size_t>(it - t.begin());
  };
  const std::size_t p = find("pebbles");
  const auto count = static_cast<std::size_t>(std::stoi(t[p + 1]));
  std::vector<Sphere> pebbles;
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t at = p + 2 + 4 * k;
    pebbles.push_back({{std::stod(t[at + 1]), std::stod(t[at + 2]), std::stod(t[at + 3])}, std::stod(t[at])});
  }
  expect_body_frame(d, pebbles, 1e-6, "pfc");
  EXPECT_NEAR(std::stod(t[find("volume") + 1]) / d.clump.union_unit.volume, 1, 1e-12);
  const std::size_t in = find("inertia");
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(std::stod(t[in + 1 + static_cast<std::size_t>(k)]) / d.clump.principal_moments[k], 1, 1e-12);
  for (int k = 3; k < 6; ++k) EXPECT_EQ(std::stod(t[in + 1 + static_cast<std::size_t>(k)]), 0);
}

// EDEM Creator's multi-sphere table, as pasted: tab-separated X, Y, Z, physical radius, contact
// radius in mm, one row a sphere; EDEM requires the spheres centred on the COM and along the
// principal axes, and computes mass and inertia itself.
TEST(ExportReaders, EdemTableIsCentredOnTheUnionComAlongItsAxes) {
  const ClumpDocument d = asymmetric();
  std::vector<Sphere> spheres;
  for (const auto& l : lines_of(file(export_clump(d, ExportTarget::edem, {}), "clump_edem.txt"))) {
    if (l.empty() || l[0] == '#') continue;
    const auto v = split(l, '\t');
    ASSERT_EQ(v.size(), 5u) << l;
    EXPECT_EQ(v[3], v[4]) << "physical and contact radius";
    spheres.push_back({{std::stod(v[0]) * 1e-3, std::stod(v[1]) * 1e-3, std::stod(v[2]) * 1e-3}, std::stod(v[3]) * 1e-3});
  }
  expect_body_frame(d, spheres, 1e-6, "edem (9 digits, mm)");
}
