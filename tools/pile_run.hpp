#pragma once
// Terminal pieces shared by `clumpkit pile`, `repose`, `study` and `calibrate`: the progress
// line of a pile, the read-out in lines, the range check of --scale, the measured values.
#include "clumpkit/dem/piling.hpp"
#include "clumpkit/study/statistics.hpp"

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

// A measured value MEAN[:SD[:N]] given to `option` (study::parse_measured), with a warning when
// an SD comes without its N (3 laboratory repeats are then assumed).
study::Measured measured_option(const std::string& text, const std::string& option, double lo = 0, double hi = 90,
                                const std::string& unit = "degrees");

}  // namespace clumpkit::cli
