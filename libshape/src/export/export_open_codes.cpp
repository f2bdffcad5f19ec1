// MercuryDPM (MClump directory), Chrono (PyChrono script), Chrono DEM-Engine (CSV + C++),
// Kratos DEM (.clu).
#include "export_common.hpp"

namespace clumpkit::shape::exporter {

ExportResult mercurydpm(const Scaled& c) {
  ExportResult r;
  // Drivers/Clump/ClumpHeaders/ClumpInput.h reads <source>/Tools/MClump/Clumps/NAME/{Clump/Clump.txt,
  // Inertia/Mass.txt, Inertia/TOI.txt, Inertia/PD.txt} with std::stof, and the stock drivers hand
  // Mass.txt and TOI.txt to ClumpParticle::setClumpMass and setInitInertia as they stand: so the
  // values are the physical ones (kg, kg m^2), not MClump's density-1 ones.
  const std::string d = c.name + "_mercurydpm/";
  const std::string pebbles = sphere_rows(c, ",");
  std::string toi, pd;
  for (int i = 0; i < 3; ++i) {
    toi += fmt::format("{},{},{}\n", num(c.inertia(i, 0)), num(c.inertia(i, 1)), num(c.inertia(i, 2)));
    pd += i == 0 ? "1,0,0\n" : i == 1 ? "0,1,0\n" : "0,0,1\n";
  }
  std::string readme = header(c, "#", "full 3x3 tensor in kg m^2, row-wise (Inertia/TOI.txt)");
  readme += fmt::format(
      "# MClump layout with physical values: Clump/Clump.txt (x,y,z,r in m), Inertia/Mass.txt (kg), Inertia/TOI.txt\n"
      "# (kg m^2), Inertia/PD.txt (the principal directions: identity, the body frame is principal).\n"
      "# Copy this folder as <MercuryDPM source>/Tools/MClump/Clumps/{0}/ : Drivers/Clump/ClumpHeaders/ClumpInput.h\n"
      "# (LoadClumps) lists every folder there as a clump, by name, and the drivers pass Mass.txt and TOI.txt to\n"
      "# setClumpMass and setInitInertia unchanged. The older Drivers/Clump/ClumpHeaders/ClumpIO.h (load_clumps) reads\n"
      "# Tools/MClump/clumps/ (lower case) and lower-case files inside: clump/clump.txt, inertia/mass.txt,\n"
      "# inertia/toi.txt, inertia/pd.txt; for it copy the folder as Tools/MClump/clumps/{0}/ and rename those four.\n"
      "# Either reader crashes (readdir on a directory it could not open) when its clumps folder is missing.\n"
      "# Both parse the numbers with std::stof (7 significant digits). The same body in C++:\n"
      "#   ClumpParticle p; p.setClump(); for each pebble p.addPebble(Vec3D(x, y, z), r);\n"
      "#   p.setPrincipalDirections(Matrix3D(1, 0, 0, 0, 1, 0, 0, 0, 1));\n"
      "#   p.setInitInertia(MatrixSymmetric3D({1}, 0, 0, {2}, 0, {3})); p.setClumpMass({4});\n",
      c.name, num(c.inertia(0, 0)), num(c.inertia(1, 1)), num(c.inertia(2, 2)), num(c.mass));
  r.files = {{d + "Clump/Clump.txt", pebbles},
             {d + "Inertia/Mass.txt", num(c.mass) + "\n"},
             {d + "Inertia/TOI.txt", toi},
             {d + "Inertia/PD.txt", pd},
             {d + "README.txt", readme}};
  return r;
}

ExportResult chrono(const Scaled& c) {
  ExportResult r;
  std::string py = header(c, "#", "SetInertiaXX(I1, I2, I3) and SetInertiaXY(0, 0, 0), about the COM (the body origin)");
  py += "# PyChrono: a ChBody with one collision sphere and one visual sphere per sphere at its body-frame position, so\n"
        "# that the body origin is the union's centre of mass, and the exact union mass and principal moments; the way\n"
        "# Chrono's own demos build a body (ChBodyEasyClusterOfSpheres would sum the spheres, overlaps twice, and put\n"
        "# the origin at their barycentre). Chrono 9 and later: ChVector3d, ChFramed, ChCollisionShapeSphere with\n"
        "# AddCollisionShape and EnableCollision, ChVisualShapeSphere. Chrono 8: ChVectorD, ChFrameD, the body's\n"
        "# collision model (ClearModel, AddSphere, BuildModel) and SetCollide, ChSphereShape. The script uses whichever\n"
        "# the installed PyChrono has. `material`: a ChContactMaterialNSC/SMC (Chrono 9) or ChMaterialSurfaceNSC/SMC (8).\n"
        "import pychrono as chrono\n\n"
        "CHRONO_9 = hasattr(chrono, 'ChCollisionShapeSphere')\n"
        "ChVector = chrono.ChVector3d if CHRONO_9 else chrono.ChVectorD\n"
        "ChFrame = chrono.ChFramed if CHRONO_9 else chrono.ChFrameD\n"
        "VisualSphere = chrono.ChVisualShapeSphere if CHRONO_9 else chrono.ChSphereShape\n\n";
  py += fmt::format("{}_SPHERES = [  # x, y, z, r in m, body frame\n", c.name);
  for (const auto& s : c.spheres)
    py += fmt::format("    ({}, {}, {}, {}),\n", num(s.centre.x()), num(s.centre.y()), num(s.centre.z()), num(s.radius));
  py += "]\n\n";
  py += fmt::format(
      "def make_{0}(material, visualize=True, collide=True):\n"
      "    body = chrono.ChBody()\n"
      "    body.SetMass({1})\n"
      "    body.SetInertiaXX(ChVector({2}, {3}, {4}))\n"
      "    body.SetInertiaXY(ChVector(0.0, 0.0, 0.0))\n"
      "    if collide and not CHRONO_9:\n"
      "        body.GetCollisionModel().ClearModel()\n"
      "    for x, y, z, r in {0}_SPHERES:\n"
      "        at = ChVector(x, y, z)\n"
      "        if collide and CHRONO_9:\n"
      "            body.AddCollisionShape(chrono.ChCollisionShapeSphere(material, r), ChFrame(at))\n"
      "        elif collide:\n"
      "            body.GetCollisionModel().AddSphere(material, r, at)\n"
      "        if visualize:\n"
      "            body.AddVisualShape(VisualSphere(r), ChFrame(at))\n"
      "    if collide and CHRONO_9:\n"
      "        body.EnableCollision(True)\n"
      "    elif collide:\n"
      "        body.GetCollisionModel().BuildModel()\n"
      "        body.SetCollide(True)\n"
      "    return body\n",
      c.name, num(c.mass), num(c.moments[0]), num(c.moments[1]), num(c.moments[2]));
  r.files = {{c.name + "_chrono.py", py}};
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
