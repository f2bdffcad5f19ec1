#include "clumpkit/shape/fit_record.hpp"

#include <fmt/format.h>

namespace clumpkit::shape {

const char* containment_name(Containment c) { return c == Containment::free ? "free" : "inside"; }

const char* start_name(int start_kept) {
  return start_kept == 1 ? "greedy" : start_kept == 2 ? "k-means" : start_kept == 3 ? "greedy, unpolished" : "";
}

FitRecord fit_record(const FitResult& r, const FitOptions& o) {
  FitRecord f;
  f.spheres = static_cast<int>(r.spheres.size());
  f.n = std::to_string(f.spheres);
  f.allow_components = o.allow_components;
  f.min_radius = r.min_radius;
  f.radius = o.radius;
  f.no_overlap = o.no_overlap;
  f.containment_tolerance = r.containment_tolerance;
  f.containment = o.containment;
  f.waviness_weight = o.waviness_weight;
  f.inertia_weight = o.inertia_weight;
  f.seed = o.seed;
  f.volume_samples = o.volume_samples;
  f.surface_samples = o.surface_samples;
  f.algorithm = r.algorithm;
  f.max_protrusion = r.max_protrusion;
  f.centres_moved = r.centres_moved;
  f.reach = r.reach;
  f.evaluations = r.evaluations;
  f.final_objective = r.objective;
  f.seconds = r.seconds;
  f.start_kept = r.start;
  f.stages = r.stages;
  return f;
}

std::vector<std::string> fit_notes(const FitResult& r) {
  std::vector<std::string> notes;
  if (r.reach < 0.97)
    notes.push_back(fmt::format("spheres of the minimum radius {:.4g} mm inside the mesh can reach only {:.1f} % of its "
                                "volume: the rest (thin rims, tips) stays empty whatever N, which lowers the precision "
                                "and the mass-matched moments most (the missing volume lies far from the centre); a "
                                "smaller minimum radius reaches more at a shorter time step, free containment trades "
                                "it against spheres sticking out",
                                r.min_radius * 1e3, 100 * r.reach));
  if (r.centres_moved > 0)
    notes.push_back(fmt::format("{} sphere centres moved inward so that spheres of the minimum radius stay inside "
                                "the tolerance",
                                r.centres_moved));
  if (r.no_overlap_shrunk > 0)
    notes.push_back(fmt::format("{} spheres shrank below the minimum radius {:.4g} mm to stop overlapping their "
                                "neighbours (the smallest is {:.4g} mm): it sets the DEM time step",
                                r.no_overlap_shrunk, r.min_radius * 1e3, r.smallest_radius * 1e3));
  return notes;
}

}  // namespace clumpkit::shape
