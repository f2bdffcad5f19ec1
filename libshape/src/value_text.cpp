#include "clumpkit/value_text.hpp"

#include <fmt/format.h>

#include <cmath>

namespace clumpkit {

std::string value_or_none(double value, std::string_view unit, int decimals) {
  if (!std::isfinite(value)) return "none";
  return fmt::format("{:.{}f}{}", value, decimals, unit);
}

std::string plus_minus(double value, double uncertainty, std::string_view unit, int decimals) {
  if (!std::isfinite(value)) return "none";
  if (!std::isfinite(uncertainty)) return value_or_none(value, unit, decimals);
  return fmt::format("{:.{}f} ± {:.{}f}{}", value, decimals, uncertainty, decimals, unit);
}

}  // namespace clumpkit
