#include "clumpkit/shape/units.hpp"

#include "clumpkit/error.hpp"

namespace clumpkit::shape {

double metres_per(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::mm: return 1e-3;
    case LengthUnit::cm: return 1e-2;
    case LengthUnit::m: return 1.0;
    case LengthUnit::in: return 0.0254;
  }
  return 1.0;
}

LengthUnit parse_length_unit(std::string_view text) {
  if (text == "mm") return LengthUnit::mm;
  if (text == "cm") return LengthUnit::cm;
  if (text == "m") return LengthUnit::m;
  if (text == "in") return LengthUnit::in;
  throw Error("unknown length unit '" + std::string(text) + "'; use one of mm, cm, m, in");
}

std::string to_string(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::mm: return "mm";
    case LengthUnit::cm: return "cm";
    case LengthUnit::m: return "m";
    case LengthUnit::in: return "in";
  }
  return "?";
}

}  // namespace clumpkit::shape
