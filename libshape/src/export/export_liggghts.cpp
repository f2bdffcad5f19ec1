// LIGGGHTS-PUBLIC 3.x: spheres file (x y z r, whitespace) + fix particletemplate/multisphere
// with the exact mass and inertia tensor (Ixx Ixy Ixz Iyy Iyz Izz) and use_density, which
// requires COM-centred coordinates (ours are).
#include "export_common.hpp"

namespace clumpkit::shape::exporter {

// A distinct prime > 10000 for the k-th template's seed (LIGGGHTS requires primes).
long template_seed(int k) {
  long p = 15485863 + 2L * (k - 1) * 1000;
  const auto prime = [](long n) {
    for (long d = 3; d * d <= n; d += 2)
      if (n % d == 0) return false;
    return n % 2 != 0;
  };
  while (!prime(p)) ++p;
  return p;
}

ExportResult liggghts(const Scaled& c) {
  ExportResult r;
  std::string spheres = header(c, "#", "in the snippet, as LIGGGHTS orders it: Ixx Ixy Ixz Iyy Iyz Izz");
  spheres += "# x y z r (m), whitespace separated, one sphere per line\n";
  spheres += sphere_rows(c, " ");
  const std::string file = c.name + ".multisphere";
  const auto& I = c.inertia;
  std::string snippet = header(c, "#", "Ixx Ixy Ixz Iyy Iyz Izz (LIGGGHTS order), about the COM, body axes");
  snippet += fmt::format(
      "# Paste after the material definitions (units si, atom_style sphere, newton off). The seeds must be primes\n"
      "# > 10000. use_density keeps the given mass and inertia and skips LIGGGHTS' Monte Carlo COM (the file is\n"
      "# already COM-centred); volume_limit must come before nspheres.\n"
      "fix pts_{0} all particletemplate/multisphere {11} atom_type 1 density constant {1} volume_limit 1e-18 &\n"
      "    nspheres {2} ntry 1000000 spheres file {3} scale 1.0 type {12} &\n"
      "    mass {4} inertia_tensor {5} {6} {7} {8} {9} {10} use_density\n"
      "fix pdd_{0} all particledistribution/discrete 15485867 1 pts_{0} 1.0\n"
      "# then e.g.: fix ins all insert/pack seed 32452843 distributiontemplate pdd_{0} insert_every once &\n"
      "#     overlapcheck yes orientation random all_in yes particles_in_region 100 region REGION\n"
      "fix integr all multisphere\n",
      c.name, num(c.density), c.count(), file, num(c.mass), num(I(0, 0)), num(I(0, 1)), num(I(0, 2)), num(I(1, 1)),
      num(I(1, 2)), num(I(2, 2)), template_seed(c.template_index), c.template_index);
  r.files = {{file, spheres}, {c.name + ".liggghts", snippet}};
  return r;
}

}  // namespace clumpkit::shape::exporter
