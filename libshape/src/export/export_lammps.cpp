// LAMMPS: molecule template with the mass/com/inertia header (Ixx Iyy Izz Ixy Ixz Iyz; used
// by fix deposit/pour ... rigid), per-sphere Masses that add up to the body mass with their
// barycentre at the union COM (fix gravity pulls each atom: any other masses put a torque on
// the body), and an infile for fix rigid/small on bodies from create_atoms or read_data, where
// LAMMPS ignores the header and would sum the spheres.
#include "clumpkit/shape/sphere_masses.hpp"
#include "export_common.hpp"

namespace clumpkit::shape::exporter {

ExportResult lammps(const Scaled& c) {
  ExportResult r;
  const auto& I = c.inertia;
  std::string mol = header(c, "#", "Ixx Iyy Izz Ixy Ixz Iyz (LAMMPS order), about the COM, template axes");
  mol = "# " + mol.substr(2);  // the first line is skipped by LAMMPS: keep it a comment
  const SphereMasses masses = equivalent_sphere_masses(c.spheres, c.mass, c.inertia);
  mol += fmt::format("# Masses (per sphere) reproduce the union's {}\n", to_string(masses.match));
  if (masses.match < MassMatch::centre)
    r.warnings.push_back("lammps: no positive per-sphere masses put their barycentre at the union COM: fix gravity "
                         "puts a torque on the body; hand gravity over as a body force instead");
  mol += fmt::format("\n{} atoms\n{} mass\n0 0 0 com\n{} {} {} {} {} {} inertia\n\nCoords\n\n", c.count(), num(c.mass),
                     num(I(0, 0)), num(I(1, 1)), num(I(2, 2)), num(I(0, 1)), num(I(0, 2)), num(I(1, 2)));
  for (std::size_t i = 0; i < c.count(); ++i)
    mol += fmt::format("{} {} {} {}\n", i + 1, num(c.spheres[i].centre.x()), num(c.spheres[i].centre.y()),
                       num(c.spheres[i].centre.z()));
  mol += "\nTypes\n\n";
  for (std::size_t i = 0; i < c.count(); ++i) mol += fmt::format("{} 1\n", i + 1);
  mol += "\nDiameters\n\n";
  for (std::size_t i = 0; i < c.count(); ++i) mol += fmt::format("{} {}\n", i + 1, num(2 * c.spheres[i].radius));
  mol += "\nMasses\n\n";
  for (std::size_t i = 0; i < c.count(); ++i) mol += fmt::format("{} {}\n", i + 1, num(masses.mass[i]));

  // Geometric centre: LAMMPS places a template's geometric centre at the insertion point.
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  for (const auto& s : c.spheres) g += s.centre;
  g /= static_cast<double>(c.count());
  std::string infile = header(c, "#", "ixx iyy izz ixy ixz iyz (LAMMPS infile order)");
  infile += fmt::format(
      "# fix rigid/small infile: one line per body, for bodies made by create_atoms ... mol {0}. This one is the body\n"
      "# created by `create_atoms 0 single 0 0 0 mol {0} SEED rotate 0 0 0 1` (no rotation): its COM is the insertion point minus\n"
      "# the geometric centre ({1} {2} {3}). For more bodies add a line each with their ID and COM (and the\n"
      "# inertia rotated into the box frame if the body is rotated).\n"
      "# ID masstotal xcm ycm zcm ixx iyy izz ixy ixz iyz vxcm vycm vzcm lx ly lz ixcm iycm izcm\n1\n"
      "1 {4} {5} {6} {7} {8} {9} {10} {11} {12} {13} 0 0 0 0 0 0 0 0 0\n",
      c.name, num(g.x()), num(g.y()), num(g.z()), num(c.mass), num(-g.x()), num(-g.y()), num(-g.z()), num(I(0, 0)),
      num(I(1, 1)), num(I(2, 2)), num(I(0, 1)), num(I(0, 2)), num(I(1, 2)));

  std::string snippet = header(c, "#", "see the molecule file");
  snippet += fmt::format(
      "# atom_style sphere; atom_modify map array; units si. Spheres of one body must not interact, and each\n"
      "# needs a molecule ID:\n"
      "fix prop all property/atom mol ghost yes\n"
      "molecule {0} {0}.mol\n"
      "neigh_modify exclude molecule/intra all\n"
      "comm_modify vel yes\n"
      "# Path 1, insertion: the header's mass, COM and inertia are used. `reinit no` keeps them: with the\n"
      "# default `reinit yes` the next run recomputes the body from its atoms (overlaps counted twice).\n"
      "#   fix rig all rigid/small molecule mol {0} reinit no\n"
      "#   fix dep all deposit 100 0 100 12345 region REGION mol {0} rigid rig\n"
      "# Path 2, create_atoms or read_data: LAMMPS ignores the header and sums the spheres (overlaps twice),\n"
      "# so hand the exact values over in the infile. `rotate 0 0 0 1`: without it create_atoms turns the\n"
      "# molecule at random and the infile's COM and tensor no longer belong to its atoms.\n"
      "#   create_atoms 0 single 0 0 0 mol {0} 12345 rotate 0 0 0 1   (type 0: the molecule's types are offsets)\n"
      "#   fix rig all rigid/small molecule infile {0}.infile reinit no\n"
      "# fix gravity pulls each atom by its mass: the Masses put their barycentre at the union COM, so gravity\n"
      "# puts no torque on the body.\n"
      "# Do not use rigid/nve*: those variants do not rotate granular bodies (lammps/lammps#1657).\n",
      c.name);
  r.files = {{c.name + ".mol", mol}, {c.name + ".infile", infile}, {c.name + ".lammps", snippet}};
  return r;
}

}  // namespace clumpkit::shape::exporter
