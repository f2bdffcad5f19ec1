#pragma once
// Length units at the file boundary. Inside clumpkit everything is SI (metres).
#include <string>
#include <string_view>

namespace clumpkit::shape {

enum class LengthUnit { mm, cm, m, in };

// Metres per unit of `unit`.
double metres_per(LengthUnit unit);
// Parses "mm", "cm", "m", "in"; throws clumpkit::Error naming the accepted units otherwise.
LengthUnit parse_length_unit(std::string_view text);
std::string to_string(LengthUnit unit);

}  // namespace clumpkit::shape
