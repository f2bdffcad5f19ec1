// Yade: a script that builds the clump and overrides Yade's summed mass and inertia with the
// exact values (principal, ascending: our body frame is Yade's eigen frame), and a textClumps
// file (x y z r clumpId, five columns).
#include "export_common.hpp"

namespace clumpkit::shape::exporter {

ExportResult yade(const Scaled& c) {
  ExportResult r;
  std::string text = header(c, "#", "not in this file (see the .py)");
  text += "#format x_y_z_r_clumpId\n";
  text += sphere_rows(c, " ", " 0");
  std::string py = header(c, "#", "principal moments (Yade state.inertia), ascending");
  py += "# Run inside Yade (yade -n -x this.py, or exec it). Yade sums overlapping spheres by default\n"
        "# (discretization=0), so the exact union values are set on the clump afterwards.\n"
        "from yade import utils\n"
        "from yade import Vector3\n\n";
  py += fmt::format("{}_spheres = [\n", c.name);
  for (const auto& s : c.spheres)
    py += fmt::format("    (({}, {}, {}), {}),\n", num(s.centre.x()), num(s.centre.y()), num(s.centre.z()), num(s.radius));
  py += "]\n\n";
  py += fmt::format(
      "def add_{0}(position=Vector3(0, 0, 0), material=-1):\n"
      "    \"\"\"Adds one {0} clump with its body frame at `position`; returns the clump id.\"\"\"\n"
      "    cid, ids = O.bodies.appendClumped([utils.sphere(Vector3(*c) + position, r, material=material)\n"
      "                                       for c, r in {0}_spheres])\n"
      "    b = O.bodies[cid]\n"
      "    b.state.mass = {1}\n"
      "    b.state.inertia = Vector3({2}, {3}, {4})\n"
      "    return cid\n",
      c.name, num(c.mass), num(c.moments[0]), num(c.moments[1]), num(c.moments[2]));
  r.files = {{c.name + "_yade.py", py}, {c.name + "_yade.txt", text}};
  r.warnings.push_back("yade: ymport.textClumps computes mass and inertia itself (summed unless discretization > 0); "
                       "use the .py, which sets the exact values");
  return r;
}

}  // namespace clumpkit::shape::exporter
