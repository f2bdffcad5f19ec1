#pragma once
// From a fit to a complete clump document: canonical frame, effective density, metrics, notes.
#include "clumpkit/shape/clump_file.hpp"
#include "clumpkit/shape/fit_clump.hpp"
#include "clumpkit/shape/mesh.hpp"
#include "clumpkit/shape/units.hpp"

#include <optional>

namespace clumpkit::shape {

// What is known of one real particle. Neither: density 1000 kg/m^3 is assumed (and said).
struct MassSpec {
  std::optional<double> mass;     // kg
  std::optional<double> density;  // kg/m^3 of the real particle (on the mesh volume)
};

// Sets the clump's effective density rho_eff = m / V_C, m the particle's mass (given, or the
// density times the mesh volume), and records in doc.notes when mass, density and mesh volume
// disagree by more than 2 %, with the numbers.
void apply_mass(ClumpDocument& doc, double mesh_volume, const MassSpec& spec);

// Canonical clump + metrics against the mesh + effective density.
ClumpDocument make_clump_document(const Mesh& mesh, const std::vector<Sphere>& mesh_frame_spheres,
                                  const MassSpec& spec, const TimeStepMaterial& material);

// The document of fit `result` (made with `options`) as `clumpkit fit` writes it, less the
// source file's path and hash: make_clump_document, the fit's notes (a lowered minimum radius
// said in `unit`), the mesh's properties and the fit record with n = `n` (a count, or "auto").
ClumpDocument fitted_clump_document(const Mesh& mesh, const FitResult& result, const FitOptions& options, const MassSpec& spec,
                                    const TimeStepMaterial& material, LengthUnit unit, const std::string& n);

}  // namespace clumpkit::shape
