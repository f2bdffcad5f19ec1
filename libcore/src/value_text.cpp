#include "clumpkit/value_text.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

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

NumberText read_number(std::string_view text) {
  NumberText n;
  if (text.empty()) return {0, "an empty field"};
  const std::string s(text);  // strtod needs the terminating NUL
  errno = 0;
  char* end = nullptr;
  n.value = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || std::isspace(static_cast<unsigned char>(s[0]))) n.why = fmt::format("'{}' is not a number", s);
  else if (errno == ERANGE && std::isinf(n.value)) n.why = fmt::format("'{}' is beyond what a double holds", s);
  return n;
}

}  // namespace clumpkit
