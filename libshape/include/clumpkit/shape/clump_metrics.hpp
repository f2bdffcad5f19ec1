#pragma once
// How well a clump represents its particle (definitions: shared clump-metrics.md).
// Volumes are integrated exactly along lines of a 2-D grid (mesh crossings against sphere
// chords), so only the 2-D quadrature over the line grid carries error.
#include "clumpkit/shape/clump.hpp"
#include "clumpkit/shape/mesh.hpp"

#include <Eigen/Dense>

namespace clumpkit::shape {

struct MetricOptions {
  int lines_across = 240;        // grid lines across the largest extent
  int surface_samples = 20000;   // points on the mesh surface for the surface deviation
  std::uint64_t seed = 1;
};

struct ClumpMetrics {
  double precision = 0;            // 1 - |C △ T| / |T|
  double dice = 0;                 // 2|C ∩ T| / (|C| + |T|)
  double iou = 0;                  // |C ∩ T| / |C ∪ T|
  double volume_ratio = 0;         // V_C / V_T
  double inside_fraction = 0;      // |C ∩ T| / |C|
  double coverage = 0;             // |C ∩ T| / |T|
  Eigen::Vector3d inertia_ratio;   // I_k,C / I_k,T, same density
  Eigen::Vector3d inertia_ratio_mass_matched;  // with rho_eff = m_T / V_C
  double com_offset = 0;           // |x_C - x_T| / r_eq
  double surface_deviation_rms = 0;  // RMS of d(p) / r_eq over the mesh surface
  double surface_deviation_max = 0;  // max |d(p)| / r_eq (one-sided Hausdorff)
  double max_protrusion = 0;       // max_i (r_i - signed distance of c_i) / r_eq: how far the worst sphere sticks out (<= 0: all inside)
  int sphere_groups = 0;           // connected groups of overlapping spheres (1: one rigid piece)
  double area_ratio = 0;           // A_C / A_T
  double sphericity_clump = 0, sphericity_mesh = 0;
  double min_radius = 0;           // m
  double line_spacing = 0;         // m, of the line grid
};

// Metrics of a clump against a closed mesh in the mesh's own frame.
ClumpMetrics clump_metrics(const Clump& clump, const Mesh& mesh, const MetricOptions& options = {});

// Rayleigh time step (EDEM): T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766).
double rayleigh_time_step(double radius, double density, double shear_modulus, double poisson_ratio);

}  // namespace clumpkit::shape
