#pragma once
// The "which N?" table: each sphere count fitted, with what it buys (precision, the inertia's
// error) and what it costs (the DEM time step its smallest sphere allows, the fit's seconds),
// as CSV and as an SVG plot. `clumpkit fit -n auto` and `fit -n 9,15,28` write it.
#include "clumpkit/shape/clump_file.hpp"

#include <string>
#include <vector>

namespace clumpkit::shape {

struct LadderRow {
  int spheres = 0;
  double precision = 0;      // 1 - |C △ T| / |T|
  double inertia_error = 0;  // max over the principal axes of |1 - mass-matched moment ratio|
  double time_step = 0;      // s: the Rayleigh step of the smallest sphere (the document's material)
  double fit_seconds = 0;
  std::string note;          // why a count did not fit, or "chosen"
};

// The row of a fitted clump document (its metrics against the mesh are needed).
LadderRow ladder_row(const ClumpDocument& doc, double fit_seconds);

std::string ladder_csv(const std::vector<LadderRow>& rows);
// Precision and the inertia's error against N (left, 0 to 1), the time step against N (right).
std::string ladder_svg(const std::vector<LadderRow>& rows, const std::string& title);

}  // namespace clumpkit::shape
