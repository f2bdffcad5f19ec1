#pragma once
// Reading TOML configs with errors that name the file, the key and what is expected
// (scenarios and piling configs share it).
#include "clumpkit/bounds.hpp"
#include "clumpkit/dem/world.hpp"
#include "clumpkit/error.hpp"

#include <Eigen/Dense>
#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <optional>
#include <set>
#include <string>

namespace clumpkit::dem {

struct Reader {
  std::string file;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw Error(fmt::format("{}: {}: {}", file, key, what));
  }

  void only(const toml::table& t, const std::string& where, const std::set<std::string>& allowed) const {
    for (const auto& [k, v] : t)
      if (!allowed.count(std::string(k.str()))) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(where + std::string(k.str()), "unknown key; allowed here: " + list);
      }
  }

  double number(const toml::table& t, const std::string& where, const std::string& key, std::optional<double> fallback,
                double lo = -INFINITY, double hi = INFINITY) const {
    const auto* node = t.get(key);
    if (!node) {
      if (fallback) return *fallback;
      fail(where + key, "missing (a number is required)");
    }
    const auto v = node->value<double>();
    if (!v) fail(where + key, "must be a number");
    if (!std::isfinite(*v) || *v < lo || *v > hi)
      fail(where + key, fmt::format("{} is out of range [{:g}, {:g}]", *v, lo, hi));
    return *v;
  }

  // A value of a physical kind, within that kind's bound (clumpkit/bounds.hpp).
  double number(const toml::table& t, const std::string& where, const std::string& key, std::optional<double> fallback,
                const Bound& bound) const {
    return number(t, where, key, fallback, bound.lo, bound.hi);
  }

  Eigen::Vector3d vec3(const toml::table& t, const std::string& where, const std::string& key,
                       std::optional<Eigen::Vector3d> fallback) const {
    const auto* node = t.get(key);
    if (!node) {
      if (fallback) return *fallback;
      fail(where + key, "missing (a list of 3 numbers is required)");
    }
    const auto* a = node->as_array();
    if (!a || a->size() != 3) fail(where + key, "must be a list of 3 numbers");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) {
      const auto x = (*a)[i].value<double>();
      if (!x || !std::isfinite(*x)) fail(where + key, "must be a list of 3 finite numbers");
      v[i] = *x;
    }
    return v;
  }

  std::string text(const toml::table& t, const std::string& where, const std::string& key,
                   std::optional<std::string> fallback) const {
    const auto* node = t.get(key);
    if (!node) {
      if (fallback) return *fallback;
      fail(where + key, "missing (a string is required)");
    }
    const auto v = node->value<std::string>();
    if (!v) fail(where + key, "must be a string");
    return *v;
  }

  // The keys restitution, friction, rolling_friction, rolling_damping of one interaction
  // (the piling config's [seed_seed] and the scenario's [[interaction]] alike); others are
  // left to the caller's only().
  Interaction interaction(const toml::table& t, const std::string& where, const Interaction& fallback) const {
    Interaction i;
    i.restitution = number(t, where, "restitution", fallback.restitution, 1e-3, 1.0);
    i.friction = number(t, where, "friction", fallback.friction, 0.0, 10.0);
    i.rolling_friction = number(t, where, "rolling_friction", fallback.rolling_friction, 0.0, 1.0);
    i.rolling_damping = number(t, where, "rolling_damping", fallback.rolling_damping, 0.0, 10.0);
    return i;
  }

  RollingModel rolling_model(const toml::table& t, const std::string& where, RollingModel fallback) const {
    const auto* node = t.get("rolling_model");
    if (!node) return fallback;
    const std::string m = text(t, where, "rolling_model", std::nullopt);
    for (RollingModel k : {RollingModel::none, RollingModel::standard, RollingModel::cdt, RollingModel::epsd})
      if (m == rolling_model_name(k)) return k;
    fail(where + "rolling_model", "'" + m + "' is not one of none, standard, cdt, epsd");
  }

  const toml::array* tables(const toml::table& root, const std::string& key) const {
    const auto* node = root.get(key);
    if (!node) return nullptr;
    const auto* a = node->as_array();
    if (!a || !a->is_array_of_tables()) fail(key, "must be an array of tables ([[" + key + "]])");
    return a;
  }
};


// Parses a TOML file, a parse error becoming a clumpkit::Error with the line.
inline toml::table parse_toml(const std::string& path) {
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw Error(fmt::format("{}: not valid TOML at line {}: {}", path, e.source().begin.line, std::string(e.description())));
  }
}

}  // namespace clumpkit::dem
