// Fit quality and wall time: the sesame mesh at N = 9, 11, 15, 19, 28 and a smooth triaxial
// ellipsoid (3 x 2.25 x 1.5 mm) at N = 10, 20, 30, each against the baseline of the same run's
// starting sets alone (greedy inscribed balls and k-means, no optimisation).
// Usage: bench_fit_quality SESAME.stl
#include "clumpkit/shape/clump.hpp"
#include "clumpkit/shape/clump_metrics.hpp"
#include "clumpkit/shape/fit_clump.hpp"
#include "clumpkit/shape/mesh_io.hpp"
#include "clumpkit/shape/seed_shapes.hpp"

#include <fmt/format.h>

#include <chrono>

using namespace clumpkit::shape;
using Clock = std::chrono::steady_clock;

namespace {

void row(const std::string& name, const Mesh& mesh, int n, const FitOptions& base) {
  FitOptions start_only = base;
  start_only.max_evaluations = 1;  // baseline: the starting set as it is
  start_only.relocation_rounds = 0;
  const ClumpMetrics b = clump_metrics(canonical_clump(fit_clump(mesh, n, start_only).spheres), mesh);
  const auto t0 = Clock::now();
  const FitResult r = fit_clump(mesh, n, base);
  const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
  const ClumpMetrics m = clump_metrics(canonical_clump(r.spheres), mesh);
  fmt::print("| {} | {} | {:.4f} | {:.4f} | {:.4f} | {:.4f} | {:.4f} | {:.4f} | {:.3f} {:.3f} {:.3f} | {:.3f} {:.3f} {:.3f} | "
             "{:.4f} | {:.4f} | {:.3f} | {:.3f} | {:.3f} | {:.2f} | {:.4f} |\n",
             name, n, m.precision, m.dice, m.iou, m.volume_ratio, m.inside_fraction, m.coverage, m.inertia_ratio[0],
             m.inertia_ratio[1], m.inertia_ratio[2], m.inertia_ratio_mass_matched[0], m.inertia_ratio_mass_matched[1],
             m.inertia_ratio_mass_matched[2], m.com_offset, m.surface_deviation_rms, m.surface_deviation_max,
             m.min_radius * 1e3, m.area_ratio, secs, b.precision);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    fmt::print(stderr, "usage: bench_fit_quality SESAME.stl\n");
    return 2;
  }
  fmt::print("| mesh | N | precision | dice | IoU | V_C/V_T | inside | coverage | I ratio raw | I ratio mass-matched | "
             "COM offset | surf. dev. RMS | surf. dev. max | r_min (mm) | area ratio | fit time (s) | baseline "
             "precision (starts only) |\n|{}\n",
             "---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
  const Mesh sesame = load_mesh(argv[1]);
  const FitOptions defaults;
  for (int n : {9, 11, 15, 19, 28}) row("sesame, inside", sesame, n, defaults);
  FitOptions free = defaults;
  free.containment = Containment::free;
  row("sesame, free", sesame, 28, free);
  SeedShape e;
  e.length = 3e-3, e.width = 2.25e-3, e.thickness = 1.5e-3;
  const Mesh ellipsoid = make_seed(e);
  FitOptions small = defaults;
  small.min_radius = 0.1e-3;
  for (int n : {10, 20, 30}) row("ellipsoid, inside, r_min 0.1 mm", ellipsoid, n, small);
}
