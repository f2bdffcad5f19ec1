#pragma once
// JSON forms shared by result.json and state.json (private to libdem: public headers stay free
// of nlohmann). A number that is not finite (an angle a side does not have) is null.
#include "clumpkit/dem/piling/piling.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <vector>

namespace clumpkit::dem {

inline nlohmann::json finite_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }
inline double number_or_nan(const nlohmann::json& x) { return x.is_null() ? NAN : x.get<double>(); }

// [time s, internal deg, external deg, moving fraction] per read-out.
inline nlohmann::json drain_readouts_json(const std::vector<ReposeResult::DrainReadout>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& h : v) a.push_back({h.time, finite_or_null(h.internal_deg), finite_or_null(h.external_deg), h.moving_fraction});
  return a;
}
inline std::vector<ReposeResult::DrainReadout> drain_readouts_from_json(const nlohmann::json& a) {
  std::vector<ReposeResult::DrainReadout> v;
  for (const auto& h : a) v.push_back({h.at(0).get<double>(), number_or_nan(h.at(1)), number_or_nan(h.at(2)), h.at(3).get<double>()});
  return v;
}

}  // namespace clumpkit::dem
