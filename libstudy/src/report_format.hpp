#pragma once
// Number formats the campaign reports share (study.md, calibration.md and their JSON).
#include "clumpkit/study/statistics.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace clumpkit::study::report {

inline nlohmann::json num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

// "mean ± ci (n of m)"; a single value has no interval.
inline std::string ci(const Estimate& e, int digits = 1, const char* one = "one pile") {
  if (!std::isfinite(e.mean)) return fmt::format("— (0 of {})", e.of);
  const std::string mean = fmt::format("{:.{}f}", e.mean, digits);
  const std::string half = std::isfinite(e.ci95) ? fmt::format(" ± {:.{}f}", e.ci95, digits) : fmt::format(" ({})", one);
  return mean + half + (e.n < e.of ? fmt::format(" ({} of {})", e.n, e.of) : "");
}

inline std::string p_value(const TTest& t) { return std::isfinite(t.p) ? fmt::format("{:.2f}", t.p) : "—"; }

// Round ticks: the step 1, 2 or 5 x 10^k that gives 4 to 8 ticks over [lo, hi].
inline double tick_step(double lo, double hi) {
  const double span = std::max(hi - lo, 1e-9), base = std::pow(10, std::floor(std::log10(span / 5)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (span / (m * base) <= 8) return m * base;
  return 10 * base;
}

}  // namespace clumpkit::study::report
