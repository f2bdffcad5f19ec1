// Yade: a script that builds the clump with its body at the union COM and along the union's
// principal axes, and sets the exact mass and principal moments; and a textClumps file
// (x y z r clumpId, five columns).
//
// Yade places a clump's body at the mass-weighted barycentre of its members and along the eigen
// axes of their summed inertia (Clump::updateProperties, members' masses from their materials'
// densities). The script gives each sphere its own copy of the user's material whose density
// makes its mass the one from equivalent_sphere_masses: the barycentre is then the union COM and
// the summed tensor has no products of inertia in our frame, so Yade's body frame is ours.
#include "clumpkit/shape/sphere_masses.hpp"
#include "export_common.hpp"

#include <cmath>
#include <numbers>

namespace clumpkit::shape::exporter {

ExportResult yade(const Scaled& c) {
  ExportResult r;
  std::string text = header(c, "#", "not in this file (see the .py)");
  text += "#format x_y_z_r_clumpId\n";
  text += sphere_rows(c, " ", " 0");
  const SphereMasses masses = equivalent_sphere_masses(c.spheres, c.mass, c.inertia);
  std::string py = header(c, "#", "principal moments (Yade state.inertia), ascending");
  py += fmt::format(
      "# Run inside Yade (yade -n -x this.py, or exec it). Each sphere gets a copy of `material` with the density\n"
      "# below (its mass over its volume): Yade then puts the clump's body at the union's centre of mass and, when\n"
      "# the masses also reproduce the axes, along the union's principal axes ({}). The exact mass\n"
      "# and principal moments are set afterwards, each on the body axis Yade chose for it. Contacts do not see the\n"
      "# densities (only the other material properties, copied unchanged).\n"
      "from yade import utils\n"
      "from yade import Vector3\n"
      "import math\n\n",
      to_string(masses.match));
  py += fmt::format("# centre (m), radius (m), member density (kg/m^3)\n{}_spheres = [\n", c.name);
  for (std::size_t i = 0; i < c.count(); ++i) {
    const auto& s = c.spheres[i];
    const double volume = 4.0 / 3.0 * std::numbers::pi * std::pow(s.radius, 3);
    py += fmt::format("    (({}, {}, {}), {}, {}),\n", num(s.centre.x()), num(s.centre.y()), num(s.centre.z()),
                      num(s.radius), num(masses.mass[i] / volume));
  }
  py += "]\n";
  py += fmt::format("{}_moments = ({}, {}, {})  # principal, about x, y, z of the body frame\n", c.name,
                    num(c.moments[0]), num(c.moments[1]), num(c.moments[2]));
  py += fmt::format("{}_materials = {{}}\n\n", c.name);
  py += fmt::format(
      "def _{0}_member_material(material, k, density):\n"
      "    if isinstance(material, int) and material == -1:  # Yade's 'last defined': fixed at the first call,\n"
      "        material = {0}_materials.setdefault('default', utils.sphere(Vector3(0, 0, 0), 1).material)\n"
      "    base = utils.sphere(Vector3(0, 0, 0), 1, material=material).material\n"
      "    # one copy per sphere and material (not the copies themselves, which are the last defined after a call)\n"
      "    key = (base.id if base.id >= 0 else repr(sorted(base.dict().items())), k)\n"
      "    if key not in {0}_materials:\n"
      "        m = type(base)()\n"
      "        m.updateAttrs({{a: v for a, v in base.dict().items() if a not in ('id', 'label')}})\n"
      "        m.density = density\n"
      "        {0}_materials[key] = O.materials.append(m)\n"
      "    return {0}_materials[key]\n\n"
      "def add_{0}(position=Vector3(0, 0, 0), material=-1):\n"
      "    \"\"\"Adds one {0} clump with its body frame at `position` (axes along x, y, z); returns the clump id.\"\"\"\n"
      "    cid, ids = O.bodies.appendClumped([\n"
      "        utils.sphere(Vector3(*c) + position, r, material=_{0}_member_material(material, k, rho))\n"
      "        for k, (c, r, rho) in enumerate({0}_spheres)])\n"
      "    b = O.bodies[cid]\n"
      "    b.state.mass = {1}\n"
      "    axes = b.state.ori.toRotationMatrix()\n"
      "    # Yade's body axis k is the world axis it lies along: give it that axis' principal moment.\n"
      "    b.state.inertia = Vector3(*[{0}_moments[max(range(3), key=lambda j: abs(axes[j, k]))] for k in range(3)])\n"
      "    return cid\n",
      c.name, num(c.mass));
  r.files = {{c.name + "_yade.py", py}, {c.name + "_yade.txt", text}};
  r.warnings.push_back("yade: ymport.textClumps computes mass and inertia itself (summed unless discretization > 0); "
                       "use the .py, which sets the exact values");
  if (masses.match < MassMatch::axes)
    r.warnings.push_back(fmt::format(
        "yade: no positive member masses reproduce the union's principal axes with {} spheres (they reproduce its {}): "
        "Yade's body axes are the members' eigen axes, off the union's",
        c.count(), to_string(masses.match)));
  return r;
}

}  // namespace clumpkit::shape::exporter
