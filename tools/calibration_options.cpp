#include "calibration_options.hpp"

#include "clumpkit/error.hpp"
#include "pile_run.hpp"
#include "progress_line.hpp"

#include <fmt/format.h>

namespace clumpkit::cli {

void add_calibration_options(CLI::App& cmd, CalibrationOptions& o) {
  cmd.add_option("--measured-bulk", o.measured_bulk, "measured bulk density, kg/m^3 (also a response when given)");
  cmd.add_option("--factor", o.factors,
                 "KEY=LO:HI, a piling-config key and its range, repeatable (default: seed_seed.friction=0.34:0.67 and "
                 "seed_seed.rolling_friction=0.01:0.09)");
  cmd.add_option("--design", o.design, "bbd (3-5 factors), ccd (face-centred central composite) or lhs:K (default: bbd, or "
                                       "ccd for fewer than 3 factors)");
  cmd.add_option("--centre-points", o.centre_points, "piles at the design's centre (the pure error)")->default_val(3);
  cmd.add_option("--confirm", o.confirmations, "confirmation piles at the optimum")->default_val(3);
}

study::CalibrationSpec calibration_spec(const CalibrationOptions& o, const study::Measured& internal, const study::Measured& external,
                                        double tolerance, const dem::PilingConfig& config, const study::PileJobOptions& piles,
                                        const std::filesystem::path& dir) {
  study::CalibrationSpec spec;
  spec.internal = internal, spec.external = external;
  if (!o.measured_bulk.empty()) spec.bulk = measured_option(o.measured_bulk, "--measured-bulk", 1, 20000, "kg/m^3");
  if (o.confirmations < 2 || o.confirmations > 100) throw Error("--confirm must be 2 to 100 piles");
  spec.tolerance = tolerance;
  spec.confirmations = o.confirmations;
  spec.config = config;
  for (const auto& f : o.factors) spec.factors.push_back(study::parse_factor(f, spec.config));
  const std::size_t k = spec.factors.empty() ? study::default_calibration_factors().size() : spec.factors.size();
  // Box-Behnken needs three factors: fewer get the face-centred central composite.
  spec.design = study::parse_design(o.design.empty() ? (k >= 3 ? "bbd" : "ccd") : o.design);
  spec.design.centre_points = o.centre_points;
  study::design_points(spec.design, static_cast<int>(k));  // a design too small for its surface, before the first line
  spec.piles = piles;
  // Decks handed to another machine need no LIGGGHTS here, only a process count.
  study::check_pile_options(spec.piles);
  spec.dir = dir;
  return spec;
}

study::CalibrationResult run_calibration_shown(study::CalibrationSpec spec, const shape::Clump& clump) {
  ProgressLine line(false);
  spec.piles.progress = campaign_pile_progress(line);
  return study::run_calibration(spec, clump, {}, [&line](const study::CalibrationProgress& p) { line.out(p.message); });
}

}  // namespace clumpkit::cli
