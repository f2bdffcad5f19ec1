#pragma once
// Numbers as a person writes and reads them: a field read whole as a number, or why it is not one;
// and a value with its uncertainty, and never "nan" or "inf" where
// a measurement has no value (a side with no slope, a count whose piles all failed).
#include <string>
#include <string_view>

namespace clumpkit {

// "32.0 ± 4.4°"; "32.0°" when the uncertainty is not finite; "none" when the value is not finite.
std::string plus_minus(double value, double uncertainty, std::string_view unit = "°", int decimals = 1);
// "32.0°", or "none".
std::string value_or_none(double value, std::string_view unit = "°", int decimals = 1);

// The number a text field holds, read whole by strtod (so 1e-320 reads as the subnormal it is),
// or in `why` what is wrong: "'abc' is not a number", "'1e400' is beyond what a double holds".
// "inf" and "nan" read as themselves: a caller that needs a finite value says so.
struct NumberText {
  double value = 0;
  std::string why;  // empty: value holds the number
};
NumberText read_number(std::string_view text);

}  // namespace clumpkit
