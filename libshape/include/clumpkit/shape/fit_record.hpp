#pragma once
// What a clump file records of where its spheres came from: the mesh (path, hash, units and
// properties; or the file it was imported from) and the fit (the count asked, the settings used,
// what the fitter reports). Plain data; clump_file.cpp writes and reads it as the file's
// "source_mesh" and "fit" blocks.
#include "clumpkit/shape/fit_clump.hpp"
#include "clumpkit/shape/mesh_properties.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace clumpkit::shape {

struct SourceMesh {
  std::string path;           // the fitted mesh, as given
  std::string hash_fnv1a64;   // file_hash of it
  std::string file_units;     // its length unit (mm, m, ...)
  std::optional<MeshProperties> properties;  // SI
  std::string imported_from;  // an imported clump: the file and its format
  std::string format;
};

struct FitRecord {
  int spheres = 0;
  std::string n;                       // as asked: a count, or "auto"
  double target_precision = 0;         // -n auto's target (0: a count was asked)
  std::optional<bool> target_reached;  // -n auto: whether the count chosen reaches it
  bool allow_components = false;
  double min_radius = 0, containment_tolerance = 0;  // m, as used
  double radius = 0;                   // m: every sphere's radius, 0 when each has its own
  bool no_overlap = false;             // the spheres touch but do not overlap
  Containment containment = Containment::inside;
  double waviness_weight = 0, inertia_weight = 0;
  std::uint64_t seed = 0;
  int volume_samples = 0, surface_samples = 0;
  std::string algorithm;
  // What the fitter reports of its containment (absent in files of fitters before they did).
  std::optional<double> max_protrusion;  // m
  std::optional<int> centres_moved;
  std::optional<double> reach;
  // The optimiser's history of the start kept.
  int evaluations = 0;
  double final_objective = 0, seconds = 0;
  int start_kept = 0;  // 1 greedy, 2 k-means, 3 the greedy start unpolished (0: not recorded)
  std::vector<FitStage> stages;
};

// The record of fit `r` made with `o`; n is the count (a -n auto search sets n, the target and
// whether it was reached afterwards).
FitRecord fit_record(const FitResult& r, const FitOptions& o);

// The notes a fit leaves in its clump file: what its minimum radius cannot reach, and how many
// centres moved inward to keep spheres of that radius inside.
std::vector<std::string> fit_notes(const FitResult& r);

const char* containment_name(Containment c);
// The layout a fit kept, as the clump file names it: "greedy", "k-means", "greedy, unpolished" ("" for 0).
const char* start_name(int start_kept);

}  // namespace clumpkit::shape
