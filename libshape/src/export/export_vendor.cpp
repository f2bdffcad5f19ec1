// Codes with documented but closed formats: EDEM (Creator table to paste) and Itasca PFC
// (clump template command at unit density).
#include "export_common.hpp"

namespace clumpkit::shape::exporter {

ExportResult edem(const Scaled& c) {
  ExportResult r;
  std::string t = header(c, "#", "computed by EDEM from the spheres (it takes no user values)",
                         "EDEM requires the spheres centred on the COM and along the principal axes: they are");
  t += "# Creator > Bulk Material > Add Particle > Multi-Sphere: paste the rows below into the sphere table (tab\n"
       "# separated, mm). Source: Altair EDEM help, 'Add Multi-Sphere Particles' (2022.1, 2022.2 and the current\n"
       "# help.altair.com/edem): the table may be pasted from an external source if it matches EDEM's own table,\n"
       "# whose columns that page does not list. The rows follow the fields the page names (position X, Y, Z, the\n"
       "# physical radius, the contact radius); no EDEM document confirms the order: check the first sphere after pasting.\n"
       "# X (mm)\tY (mm)\tZ (mm)\tPhysical radius (mm)\tContact radius (mm)\n";
  for (const auto& s : c.spheres)
    t += fmt::format("{:.9g}\t{:.9g}\t{:.9g}\t{:.9g}\t{:.9g}\n", s.centre.x() * 1e3, s.centre.y() * 1e3,
                     s.centre.z() * 1e3, s.radius * 1e3, s.radius * 1e3);
  t += fmt::format("# Check in EDEM's particle properties: mass {:.9g} g, volume {:.9g} mm^3, moments {:.9g} {:.9g} "
                   "{:.9g} kg m^2.\n# Set the particle density so the mass matches: {:.9g} kg/m^3 on the union.\n",
                   c.mass * 1e3, c.volume * 1e9, c.moments[0], c.moments[1], c.moments[2], c.density);
  r.files = {{c.name + "_edem.txt", t}};
  r.warnings.push_back("edem: EDEM computes the multi-sphere mass and inertia itself; how it treats overlaps is not "
                       "documented, so compare its reported values with the ones in the file header; the sphere "
                       "table's column order is not documented either: check the first sphere after pasting");
  return r;
}

ExportResult pfc(const Scaled& c) {
  ExportResult r;
  const double v = c.volume;
  const Eigen::Matrix3d Iu = c.inertia / c.density;  // PFC templates are at unit density
  std::string t = header(c, ";", "I11 I22 I33 I12 I13 I23 at unit density (PFC template convention)");
  t += fmt::format("; radius before position in each pebble (PFC syntax)\nclump template create name '{}' pebbles {}",
                   c.name, c.count());
  for (const auto& s : c.spheres)
    t += fmt::format(" &\n    {} {} {} {}", num(s.radius), num(s.centre.x()), num(s.centre.y()), num(s.centre.z()));
  t += fmt::format(" &\n    volume {} inertia {} {} {} {} {} {}\n", num(v), num(Iu(0, 0)), num(Iu(1, 1)), num(Iu(2, 2)),
                   num(Iu(0, 1)), num(Iu(0, 2)), num(Iu(1, 2)));
  t += fmt::format("; then place clumps with their density, e.g.\n"
                   "; clump replicate name 'c1' template '{}' position 0 0 0\n; clump attribute density {}\n",
                   c.name, num(c.density));
  r.files = {{c.name + "_pfc.p3dat", t}};
  return r;
}

}  // namespace clumpkit::shape::exporter
