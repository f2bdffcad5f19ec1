#include "clumpkit/shape/clump_document.hpp"

#include "clumpkit/error.hpp"
#include "clumpkit/shape/fit_record.hpp"
#include "clumpkit/shape/mesh_properties.hpp"

#include <fmt/format.h>

#include <cmath>

namespace clumpkit::shape {

void apply_mass(ClumpDocument& doc, double mesh_volume, const MassSpec& spec) {
  constexpr double mg = 1e-6, mm3 = 1e-9;
  if (spec.mass && !(*spec.mass > 0 && std::isfinite(*spec.mass))) throw Error("the particle mass must be a positive number (kg)");
  if (spec.density && !(*spec.density > 0 && std::isfinite(*spec.density)))
    throw Error("the particle density must be a positive number (kg/m^3)");
  const double vc = doc.clump.union_unit.volume;
  double mass = 0;
  if (spec.mass) {
    mass = *spec.mass;
    if (spec.density) {
      const double implied = mass / mesh_volume;
      const double ratio = implied / *spec.density;
      if (std::abs(ratio - 1) > 0.02)
        doc.notes.push_back(fmt::format(
            "inconsistent input: a particle of {:.4g} mg on the mesh volume {:.5g} mm^3 has density {:.4g} kg/m^3, "
            "but the given density is {:.4g} kg/m^3 (a factor {:.3g}); the clump keeps the mass, so its effective "
            "density is {:.4g} kg/m^3 on the union volume {:.5g} mm^3 (with the given density instead, each particle "
            "would weigh {:.4g} mg)",
            mass / mg, mesh_volume / mm3, implied, *spec.density, ratio, mass / vc, vc / mm3,
            *spec.density * mesh_volume / mg));
    }
  } else {
    const double rho = spec.density.value_or(1000.0);
    if (!spec.density) doc.notes.push_back("no particle mass or density given: density 1000 kg/m^3 assumed");
    mass = rho * mesh_volume;
  }
  doc.particle_mass = mass;
  doc.clump.density = mass / vc;
}

ClumpDocument make_clump_document(const Mesh& mesh, const std::vector<Sphere>& spheres, const MassSpec& spec,
                                  const TimeStepMaterial& material) {
  ClumpDocument doc;
  doc.clump = canonical_clump(spheres);
  doc.material = material;
  doc.metrics = clump_metrics(doc.clump, mesh);
  apply_mass(doc, mesh_properties(mesh).volume, spec);
  add_layout_notes(doc);
  return doc;
}

ClumpDocument fitted_clump_document(const Mesh& mesh, const FitResult& result, const FitOptions& options, const MassSpec& spec,
                                    const TimeStepMaterial& material, LengthUnit unit, const std::string& n) {
  ClumpDocument doc = make_clump_document(mesh, result.spheres, spec, material);
  const double per_unit = metres_per(unit);
  if (result.min_radius < result.default_min_radius)
    doc.notes.push_back(fmt::format("minimum radius {:.4g} {}: lowered from the default T/4 ({:.4g} {}) so that {} "
                                    "spheres fit and reach the thin parts (balls of T/4 reach {:.1f} % of the volume, "
                                    "balls of this radius {:.1f} %; below {:.0f} %, or while a x0.8 step reaches {:.0f} % "
                                    "more, not below T/8, it is lowered); the smallest sphere, {:.4g} {}, sets the DEM time step",
                                    result.min_radius / per_unit, to_string(unit), result.default_min_radius / per_unit,
                                    to_string(unit), result.spheres.size(), 100 * result.default_reach,
                                    100 * result.reach, 100 * options.min_reach, 100 * options.reach_step_gain,
                                    result.smallest_radius / per_unit, to_string(unit)));
  for (const std::string& note : fit_notes(result)) doc.notes.push_back(note);
  doc.source_mesh.file_units = to_string(unit);
  doc.source_mesh.properties = mesh_properties(mesh);
  FitRecord record = fit_record(result, options);
  record.n = n;
  doc.fit = record;
  return doc;
}

}  // namespace clumpkit::shape
