#pragma once
// The part of a run's fingerprint that names its clump: every sphere (body frame) and the density,
// as exact hexadecimal floats (private to libdem; piling_fingerprint and meter_fingerprint).
#include "clumpkit/shape/clump.hpp"

#include <fmt/format.h>

#include <string>

namespace clumpkit::dem {

inline std::string clump_fingerprint_text(const shape::Clump& clump) {
  std::string t;
  for (const auto& sp : clump.spheres) t += fmt::format("{:a} {:a} {:a} {:a};", sp.centre.x(), sp.centre.y(), sp.centre.z(), sp.radius);
  return t + fmt::format("|{:a}", clump.density);
}

}  // namespace clumpkit::dem
