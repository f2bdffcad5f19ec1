// MercuryDPM (MClump directory), Chrono (PyChrono script), Chrono DEM-Engine (CSV + C++),
// Kratos DEM (.clu).
#include "export_common.hpp"

namespace clumpkit::shape::exporter {

ExportResult mercurydpm(const Scaled& c) {
  ExportResult r;
  const std::string d = c.name + "_mercurydpm/";
  const std::string pebbles = sphere_rows(c, ",");
  const Eigen::Matrix3d Iu = c.inertia / c.density;  // MClump convention: density 1
  std::string toi, pd;
  for (int i = 0; i < 3; ++i) {
    toi += fmt::format("{},{},{}\n", num(Iu(i, 0)), num(Iu(i, 1)), num(Iu(i, 2)));
    pd += i == 0 ? "1,0,0\n" : i == 1 ? "0,1,0\n" : "0,0,1\n";
  }
  std::string readme = header(c, "#", "full 3x3 tensor, row-wise, at density 1 (MClump convention)");
  readme += fmt::format(
      "# MClump layout: Clump/Clump.txt (x,y,z,r), Inertia/Mass.txt, Inertia/TOI.txt, Inertia/PD.txt, all at\n"
      "# density 1 (mass = union volume). Copy this folder to <MercuryDPM source>/Tools/MClump/Clumps/{1}/ (the\n"
      "# 2023 layout, read by Drivers/Clump/ClumpHeaders/ClumpInput.h; the clump takes the folder's name). The older\n"
      "# Drivers/MultiParticle/clump/ClumpIO.h reads lower-case paths (clump/clump.txt, inertia/mass.txt, inertia/toi.txt, inertia/pd.txt):\n"
      "# rename for it. Both readers parse the numbers as float (7 digits).\n"
      "# Scale mass and TOI by the density {0} kg/m^3, or in C++:\n"
      "#   ClumpParticle p; p.setClump(); for each pebble p.addPebble(Vec3D(x, y, z), r);\n"
      "#   p.setPrincipalDirections(Matrix3D(1, 0, 0, 0, 1, 0, 0, 0, 1));\n"
      "#   p.setInitInertia(MatrixSymmetric3D({2}, 0, 0, {3}, 0, {4})); p.setClumpMass({5});\n",
      num(c.density), c.name, num(c.inertia(0, 0)), num(c.inertia(1, 1)), num(c.inertia(2, 2)), num(c.mass));
  r.files = {{d + "Clump/Clump.txt", pebbles},
             {d + "Inertia/Mass.txt", num(c.volume) + "\n"},
             {d + "Inertia/TOI.txt", toi},
             {d + "Inertia/PD.txt", pd},
             {d + "README.txt", readme}};
  return r;
}

ExportResult chrono(const Scaled& c) {
  ExportResult r;
  std::string py = header(c, "#", "SetInertiaXX(Ixx, Iyy, Izz) and SetInertiaXY(Ixy, Ixz, Iyz), about the COM");
  py += "# PyChrono. ChBodyEasyClusterOfSpheres sums the spheres (overlaps twice) and moves the body origin to the\n"
        "# sphere-mass barycentre; the exact values are set afterwards. C++: the same calls on the ChBody.\n"
        "# Chrono 8 calls a vector ChVectorD, Chrono 9 ChVector3d: the alias below takes whichever is there.\n"
        "import pychrono as chrono\n\n"
        "ChVector = getattr(chrono, 'ChVector3d', None) or chrono.ChVectorD\n\n";
  py += fmt::format("def make_{}(material, visualize=True, collide=True):\n    positions = [\n", c.name);
  for (const auto& s : c.spheres)
    py += fmt::format("        ChVector({}, {}, {}),\n", num(s.centre.x()), num(s.centre.y()), num(s.centre.z()));
  py += "    ]\n    radii = [";
  for (std::size_t i = 0; i < c.count(); ++i) py += (i ? ", " : "") + num(c.spheres[i].radius);
  py += fmt::format(
      "]\n    body = chrono.ChBodyEasyClusterOfSpheres(positions, radii, {0}, visualize, collide, material)\n"
      "    body.SetMass({1})\n"
      "    body.SetInertiaXX(ChVector({2}, {3}, {4}))\n"
      "    body.SetInertiaXY(ChVector(0, 0, 0))\n"
      "    return body\n",
      num(c.density), num(c.mass), num(c.moments[0]), num(c.moments[1]), num(c.moments[2]));
  r.files = {{c.name + "_chrono.py", py}};
  r.warnings.push_back("chrono: the body origin is the sphere-mass barycentre, not the union COM; the offset is small "
                       "but not zero for overlapping spheres");
  return r;
}

ExportResult demengine(const Scaled& c) {
  ExportResult r;
  const std::string csv = "x,y,z,r\n" + sphere_rows(c, ",");
  std::string cpp = header(c, "//", "principal moments float3 (x, y, z)");
  cpp += fmt::format("// DEM-Engine: mass and MOI are user-supplied; the CSV is COM-centred and principal-aligned.\n"
                     "auto {0}_type = DEMSim.LoadClumpType({1}, make_float3({2}, {3}, {4}),\n"
                     "                                     \"{0}_demengine.csv\", material);\n",
                     c.name, num(c.mass), num(c.moments[0]), num(c.moments[1]), num(c.moments[2]));
  r.files = {{c.name + "_demengine.csv", csv}, {c.name + "_demengine.cpp", cpp}};
  return r;
}

ExportResult kratos(const Scaled& c) {
  ExportResult r;
  // Kratos' reader (DEMApplication/python_scripts/cluster_file_reader.py) skips lines that start
  // with "//", finds each block by its first line and reads the inertia per unit mass as one
  // value on each of the three lines after its keyword.
  std::string t = header(c, "//", "principal inertia per unit mass (I / m, m^2), one per line");
  t += fmt::format("Name\n{}\n\nBegin centers_and_radii\n", c.name);
  t += sphere_rows(c, " ");
  t += fmt::format("End centers_and_radii\n\nParticle_center_and_diameter\n0 0 0 {0}\n\nSize\n{0}\n\nVolume\n{1}\n\n"
                   "Inertia per unit mass\n{2}\n{3}\n{4}\n",
                   num(c.equivalent_diameter), num(c.volume), num(c.moments[0] / c.mass), num(c.moments[1] / c.mass),
                   num(c.moments[2] / c.mass));
  r.files = {{c.name + ".clu", t}};
  return r;
}

}  // namespace clumpkit::shape::exporter
