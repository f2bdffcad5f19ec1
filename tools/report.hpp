#pragma once
// Readable and JSON reports of clumps, shared by fit and info.
#include "clumpkit/shape/clump_file.hpp"
#include "clumpkit/shape/fit_clump.hpp"
#include "clumpkit/shape/units.hpp"

#include <nlohmann/json.hpp>

namespace clumpkit::cli {

void print_clump_summary(const shape::ClumpDocument& doc, shape::LengthUnit unit);
nlohmann::json fit_history_json(const shape::FitResult& result);

}  // namespace clumpkit::cli
