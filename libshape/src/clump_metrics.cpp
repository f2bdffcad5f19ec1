#include "clumpkit/shape/clump_metrics.hpp"

#include "clumpkit/shape/mesh_properties.hpp"
#include "mesh_oracle.hpp"
#include "random.hpp"
#include "surface_samples.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace clumpkit::shape {

double rayleigh_time_step(double radius, double density, double shear_modulus, double poisson_ratio) {
  return std::numbers::pi * radius * std::sqrt(density / shear_modulus) / (0.1631 * poisson_ratio + 0.8766);
}

ClumpMetrics clump_metrics(const Clump& clump, const Mesh& mesh, const MetricOptions& options) {
  const MeshProperties T = mesh_properties(mesh);
  const MeshOracle oracle(mesh);
  const std::vector<Sphere> spheres = mesh_frame_spheres(clump);

  // Line grid over the joint bounding box in (y, z); lines run along x.
  Bounds box = oracle.box();
  for (const auto& s : spheres) {
    box.lo = box.lo.cwiseMin(s.centre - Eigen::Vector3d::Constant(s.radius));
    box.hi = box.hi.cwiseMax(s.centre + Eigen::Vector3d::Constant(s.radius));
  }
  const double h = box.size().maxCoeff() / options.lines_across;
  const int ny = static_cast<int>(std::ceil(box.size().y() / h)), nz = static_cast<int>(std::ceil(box.size().z() / h));
  double vt = 0, vc = 0, vct = 0;
  for (int i = 0; i < ny; ++i)
    for (int j = 0; j < nz; ++j) {
      const double y = box.lo.y() + (i + 0.5) * h, z = box.lo.z() + (j + 0.5) * h;
      const auto t = oracle.inside_intervals_x(y, z);
      const auto c = union_chords(spheres, y, z);
      vt += total_length(t), vc += total_length(c), vct += overlap_length(t, c);
    }
  const double dA = h * h;
  vt *= dA, vc *= dA, vct *= dA;

  ClumpMetrics m;
  m.line_spacing = h;
  m.precision = 1 - (vc + vt - 2 * vct) / vt;
  m.dice = 2 * vct / (vc + vt);
  m.iou = vct / (vc + vt - vct);
  m.volume_ratio = clump.union_unit.volume / T.volume;
  m.inside_fraction = vct / vc;
  m.coverage = vct / vt;
  m.inertia_ratio = clump.principal_moments.cwiseQuotient(T.principal.moments);
  m.inertia_ratio_mass_matched = m.inertia_ratio / m.volume_ratio;
  const double r_eq = T.equivalent_diameter / 2;
  const Eigen::Vector3d com_mesh = clump.rotation.transpose() * (-clump.translation);
  m.com_offset = (com_mesh - T.centroid).norm() / r_eq;

  // Surface deviation d(p) = min_i(|p - c_i| - r_i) at area-weighted random points on T.
  Random rng(options.seed);
  double sum2 = 0, dmax = 0;
  for (const Eigen::Vector3d& p : surface_samples(mesh, options.surface_samples, rng)) {
    double d = 1e300;
    for (const auto& s : spheres) d = std::min(d, (p - s.centre).norm() - s.radius);
    sum2 += d * d;
    dmax = std::max(dmax, std::abs(d));
  }
  m.surface_deviation_rms = std::sqrt(sum2 / options.surface_samples) / r_eq;
  m.surface_deviation_max = dmax / r_eq;
  m.max_protrusion = max_protrusion(oracle, spheres) / r_eq;
  m.sphere_groups = sphere_groups(spheres);
  m.area_ratio = clump.union_unit.area / T.area;
  const auto sphericity = [](double v, double a) { return std::cbrt(std::numbers::pi) * std::pow(6 * v, 2.0 / 3) / a; };
  m.sphericity_clump = sphericity(clump.union_unit.volume, clump.union_unit.area);
  m.sphericity_mesh = T.sphericity;
  m.min_radius = clump.min_radius();
  return m;
}

}  // namespace clumpkit::shape
