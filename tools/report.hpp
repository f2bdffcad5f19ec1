#pragma once
// Readable and JSON reports of clumps, shared by fit and info.
#include "clumpkit/shape/clump_file.hpp"
#include "clumpkit/shape/units.hpp"

namespace clumpkit::cli {

void print_clump_summary(const shape::ClumpDocument& doc, shape::LengthUnit unit);

}  // namespace clumpkit::cli
