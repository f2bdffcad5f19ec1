#include "report.hpp"

#include <fmt/format.h>

#include <cmath>

namespace clumpkit::cli {

using namespace clumpkit::shape;

void print_clump_summary(const ClumpDocument& doc, LengthUnit unit) {
  const Clump& c = doc.clump;
  const double k = 1.0 / metres_per(unit);
  const std::string u = to_string(unit);
  fmt::print("clump: {} spheres, radius {:.4g} to {:.4g} {}\n", c.spheres.size(), c.min_radius() * k,
             c.max_radius() * k, u);
  fmt::print("union volume          {:.6g} {}^3   (sum of spheres {:.6g}, {:+.1f} %)\n", c.union_unit.volume * k * k * k,
             u, c.sum_unit.volume * k * k * k, 100 * (c.sum_unit.volume / c.union_unit.volume - 1));
  fmt::print("effective density     {:.6g} kg/m^3\n", c.density);
  if (doc.particle_mass) fmt::print("particle mass         {:.6g} mg\n", *doc.particle_mass * 1e6);
  fmt::print("mass                  {:.6g} mg (relative error bound {:.1e})\n", c.mass() * 1e6,
             c.union_unit.relative_error);
  fmt::print("principal moments     {:.5g}  {:.5g}  {:.5g} kg m^2\n", c.density * c.principal_moments[0],
             c.density * c.principal_moments[1], c.density * c.principal_moments[2]);
  if (doc.metrics) {
    const ClumpMetrics& m = *doc.metrics;
    fmt::print("precision             {:.4f}   (dice {:.4f}, IoU {:.4f})\n", m.precision, m.dice, m.iou);
    fmt::print("volume ratio          {:.4f}   (inside fraction {:.4f}, coverage {:.4f})\n", m.volume_ratio,
               m.inside_fraction, m.coverage);
    fmt::print("inertia ratio         {:.4f}  {:.4f}  {:.4f}   (mass-matched {:.4f}  {:.4f}  {:.4f})\n",
               m.inertia_ratio[0], m.inertia_ratio[1], m.inertia_ratio[2], m.inertia_ratio_mass_matched[0],
               m.inertia_ratio_mass_matched[1], m.inertia_ratio_mass_matched[2]);
    fmt::print("centre of mass offset {:.4f} r_eq\n", m.com_offset);
    fmt::print("surface deviation     RMS {:.4f}, max {:.4f} r_eq   (area ratio {:.3f})\n", m.surface_deviation_rms,
               m.surface_deviation_max, m.area_ratio);
    if (std::isnan(m.max_protrusion))
      fmt::print("largest protrusion    not in the file (recompute the metrics with --against MESH)\n");
    else
      fmt::print("largest protrusion    {:.4f} r_eq   ({})\n", m.max_protrusion,
                 m.max_protrusion <= 0 ? "every sphere inside the mesh" : "the worst sphere past the mesh surface");
  }
  const double dt = rayleigh_time_step(c.min_radius(), c.density, doc.material.shear_modulus, doc.material.poisson_ratio);
  fmt::print("Rayleigh time step    {:.4g} s   (G {:.3g} Pa, nu {:.2f}, smallest sphere)\n", dt,
             doc.material.shear_modulus, doc.material.poisson_ratio);
  for (const auto& n : doc.notes) fmt::print("note: {}\n", n);
}

}  // namespace clumpkit::cli
