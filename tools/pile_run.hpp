#pragma once
// Terminal pieces shared by `clumpkit pile`, `clumpkit repose` and `clumpkit study`: the
// progress line of a pile, the read-out in lines, the range check of --scale.
#include "clumpkit/dem/piling.hpp"

#include <functional>
#include <optional>
#include <string>

namespace clumpkit::cli {

// A one-line progress display on stderr (phase, simulated time, rms speed, ETA).
std::function<void(const dem::PilingProgress&)> pile_progress_line();

// The read-out in lines: each angle with its standard error and sides, the bins, the
// sensitivity range.
std::string repose_summary(const dem::ReposeResult& r);

// --scale S given: finite and in [0.001, 100], else an error naming the option; sets c.scale.
void apply_scale_option(dem::PilingConfig& c, const std::optional<double>& scale);

}  // namespace clumpkit::cli
