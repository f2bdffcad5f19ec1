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
      "# density 1 (mass = union volume). Scale mass and TOI by the density {} kg/m^3, or in C++:\n"
      "#   ClumpParticle p; p.setClump(); for each pebble p.addPebble(Vec3D(x, y, z), r);\n"
      "#   p.setPrincipalDirections(Matrix3D(1, 0, 0, 0, 1, 0, 0, 0, 1));\n"
      "#   p.setInitInertia(MatrixSymmetric3D({}, 0, 0, {}, 0, {})); p.setClumpMass({});\n",
      num(c.density), num(c.inertia(0, 0)), num(c.inertia(1, 1)), num(c.inertia(2, 2)), num(c.mass));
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
        "import pychrono as chrono\n\n";
  py += fmt::format("def make_{}(material, visualize=True, collide=True):\n    positions = [\n", c.name);
  for (const auto& s : c.spheres)
    py += fmt::format("        chrono.ChVectorD({}, {}, {}),\n", num(s.centre.x()), num(s.centre.y()), num(s.centre.z()));
  py += "    ]\n    radii = [";
  for (std::size_t i = 0; i < c.count(); ++i) py += (i ? ", " : "") + num(c.spheres[i].radius);
  py += fmt::format(
      "]\n    body = chrono.ChBodyEasyClusterOfSpheres(positions, radii, {0}, visualize, collide, material)\n"
      "    body.SetMass({1})\n"
      "    body.SetInertiaXX(chrono.ChVectorD({2}, {3}, {4}))\n"
      "    body.SetInertiaXY(chrono.ChVectorD(0, 0, 0))\n"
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
  // The .clu format has no comment syntax we could verify: the header goes in a note beside it.
  const std::string note = header(c, "#", "principal inertia per unit mass (Kratos .clu)");
  std::string t = fmt::format("Name\n{}\n\nBegin centers_and_radii\n", c.name);
  t += sphere_rows(c, " ");
  t += fmt::format("End centers_and_radii\n\nParticle_center_and_diameter\n0 0 0 {0}\n\nSize\n{0}\n\nVolume\n{1}\n\n"
                   "Inertia per unit mass\n{2} {3} {4}\n",
                   num(c.equivalent_diameter), num(c.volume), num(c.moments[0] / c.mass), num(c.moments[1] / c.mass),
                   num(c.moments[2] / c.mass));
  r.files = {{c.name + ".clu", t}, {c.name + ".clu.txt", note}};
  return r;
}

}  // namespace clumpkit::shape::exporter
