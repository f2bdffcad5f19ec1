#pragma once
// The calibration's options, shared by `clumpkit calibrate` and `clumpkit study --calibrate`.
#include "clumpkit/study/calibration.hpp"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace clumpkit::cli {

struct CalibrationOptions {
  std::vector<std::string> factors;
  std::string design, measured_bulk;
  int centre_points = 3, confirmations = 3;
};

// --factor, --design, --centre-points, --confirm, --measured-bulk.
void add_calibration_options(CLI::App& cmd, CalibrationOptions& o);

// The spec from the options, the measured angles, the base config and the piles' options;
// every check made before any pile runs.
study::CalibrationSpec calibration_spec(const CalibrationOptions& o, const study::Measured& internal, const study::Measured& external,
                                        double tolerance, const dem::PilingConfig& config, const study::PileJobOptions& piles,
                                        const std::filesystem::path& dir);

// Runs the calibration with its piles' progress on a progress line and its messages on stdout.
study::CalibrationResult run_calibration_shown(study::CalibrationSpec spec, const shape::Clump& clump);

}  // namespace clumpkit::cli
