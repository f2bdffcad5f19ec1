#pragma once
// Export of a clump to the DEM codes, each in the files, order, normalisation and frame it
// demands, with the exact union mass and inertia handed over wherever the code accepts them.
// Conventions per code: shared export-formats.md; what to type in each code: docs/export.md.
#include "clumpkit/shape/clump_file.hpp"
#include "clumpkit/shape/units.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace clumpkit::shape {

enum class ExportTarget { liggghts, lammps, yade, edem, pfc, mercurydpm, chrono, demengine, kratos, csv, vtp, stl };

ExportTarget parse_export_target(const std::string& name);  // throws clumpkit::Error listing the targets
std::string to_string(ExportTarget target);
std::vector<ExportTarget> all_export_targets();

struct ExportOptions {
  double scale = 1;                // lengths x s, mass x s^3, inertia x s^5
  std::optional<double> density;   // kg/m^3 on the union volume; default the clump's effective density
  std::string name = "clump";      // stem of the files written
  int template_index = 1;          // k-th template of a size family (LIGGGHTS multisphere type k)
  // The union surface (stl): its length unit, and its frame: the body frame, or the source mesh's
  // frame (x_mesh = R^T (x_body - t), so that it lays over the seed mesh; scale 1 only).
  LengthUnit surface_unit = LengthUnit::m;
  bool surface_in_mesh_frame = false;
};

// A file's name and full contents, before anything is written.
struct ExportFile {
  std::string name;
  std::string contents;
};

struct ExportResult {
  std::vector<ExportFile> files;
  std::vector<std::string> warnings;  // what the code cannot take, said plainly
};

// The files for one target (nothing written yet). Throws for a bad scale or density.
ExportResult export_clump(const ClumpDocument& doc, ExportTarget target, const ExportOptions& options);

// Writes every file of the result into dir (atomically, one by one); returns the paths.
std::vector<std::filesystem::path> write_export(const ExportResult& result, const std::filesystem::path& dir);

}  // namespace clumpkit::shape
