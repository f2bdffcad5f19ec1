#pragma once
// Numbers as a person reads them: a value with its uncertainty, and never "nan" or "inf" where
// a measurement has no value (a side with no slope, a count whose piles all failed).
#include <string>
#include <string_view>

namespace clumpkit {

// "32.0 ± 4.4°"; "32.0°" when the uncertainty is not finite; "none" when the value is not finite.
std::string plus_minus(double value, double uncertainty, std::string_view unit = "°", int decimals = 1);
// "32.0°", or "none".
std::string value_or_none(double value, std::string_view unit = "°", int decimals = 1);

}  // namespace clumpkit
