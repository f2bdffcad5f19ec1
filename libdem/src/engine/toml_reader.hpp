#pragma once
// Reading TOML configs with errors that name the file, the key and what is expected
// (scenarios and piling configs share it).
#include "clumpkit/bounds.hpp"
#include "clumpkit/dem/engine/world.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/input_file.hpp"

#include <Eigen/Dense>
#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cctype>
#include <string_view>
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

  // A count, a seed or an index: a whole number within [lo, hi] (`count = 2.5` is not 2).
  double whole(const toml::table& t, const std::string& where, const std::string& key, std::optional<double> fallback,
               double lo, double hi) const {
    const double v = number(t, where, key, fallback, lo, hi);
    if (v != std::floor(v)) fail(where + key, fmt::format("{:g} is not a whole number", v));
    return v;
  }

  // The sub-table `key` of t, nullptr when absent; a value of another kind (`box = 5`) is refused,
  // not read around.
  const toml::table* table(const toml::table& t, const std::string& where, const std::string& key) const {
    const auto* node = t.get(key);
    if (!node) return nullptr;
    const auto* table = node->as_table();
    if (!table) fail(where + key, "must be a table ([" + where + key + "] with its keys)");
    return table;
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

  // A vector of a physical kind (a gravity, a velocity) whose length is within that kind's bound.
  Eigen::Vector3d vec3(const toml::table& t, const std::string& where, const std::string& key,
                       std::optional<Eigen::Vector3d> fallback, const Bound& length) const {
    const Eigen::Vector3d v = vec3(t, where, key, fallback);
    check_length(v, where + key, length);
    return v;
  }

  // Refuses `v` (given at `key`) when its length is beyond the bound of its kind.
  void check_length(const Eigen::Vector3d& v, const std::string& key, const Bound& length) const {
    if (!(v.stableNorm() <= length.hi))  // stableNorm: |(1e300, 0, 0)| is 1e300, not inf
      fail(key, fmt::format("its length {:g} {} is beyond {} (at most {:g} {})", v.stableNorm(), length.unit, length.why,
                            length.hi, length.unit));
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

  // The [seed] table of a laboratory test (the piling box, the meter): the seed's elastic
  // constants and its size classes, each key over the value it replaces.
  void seed_table(const toml::table& root, double& shear_modulus, double& poisson, double& size_sd, int& size_classes) const {
    const auto* t = table(root, "", "seed");
    if (!t) return;
    only(*t, "seed.", {"shear_modulus", "poisson_ratio", "size_sd", "size_classes"});
    shear_modulus = number(*t, "seed.", "shear_modulus", shear_modulus, shear_modulus_bound);
    poisson = number(*t, "seed.", "poisson_ratio", poisson, poisson_ratio_bound);
    size_sd = number(*t, "seed.", "size_sd", size_sd, 0.0, 0.3);
    size_classes = static_cast<int>(whole(*t, "seed.", "size_classes", size_classes, 1, 8));
  }

  const toml::array* tables(const toml::table& root, const std::string& key) const {
    const auto* node = root.get(key);
    if (!node) return nullptr;
    const auto* a = node->as_array();
    if (!a || !a->is_array_of_tables()) fail(key, "must be an array of tables ([[" + key + "]])");
    return a;
  }
};


// The byte offset of the first byte that is not well-formed UTF-8 text (a control character other
// than tab, newline and carriage return, or a malformed or overlong sequence), or npos. toml++ 3.x as
// Debian ships it reaches an assertion or an unreachable branch on some malformed bytes (issue 18):
// they are refused before it sees them.
inline std::size_t first_bad_text_byte(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f) return i;
      ++i;
      continue;
    }
    std::size_t extra = 0;
    char32_t cp = 0, least = 0;
    if (c >= 0xc2 && c <= 0xdf) extra = 1, cp = c & 0x1fu, least = 0x80;
    else if ((c & 0xf0) == 0xe0) extra = 2, cp = c & 0x0fu, least = 0x800;
    else if (c >= 0xf0 && c <= 0xf4) extra = 3, cp = c & 0x07u, least = 0x10000;
    else return i;
    if (i + extra >= s.size()) return i;
    for (std::size_t k = 1; k <= extra; ++k) {
      const auto b = static_cast<unsigned char>(s[i + k]);
      if ((b & 0xc0) != 0x80) return i;
      cp = (cp << 6) | (b & 0x3fu);
    }
    if (cp < least || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return i;  // overlong, too large, surrogate
    i += extra + 1;
  }
  return std::string_view::npos;
}

// Where toml++ 3.x (Debian's) is known to fail on malformed input, checked before it parses: bytes
// outside strings and comments must be ASCII (it reaches an unreachable branch on e.g. the bytes
// C3 8C 5B 73 73), and a [table] header must be dotted bare or quoted keys (it asserts in
// parse_key on e.g. `[{imulation]`). Returns what is wrong and the line, or "".
// A table header, [a.b] or [[a.b]], whose names are bare (letters, digits, _ and -) or quoted,
// with a comment after it: one pass over the line, so that no line, however long, can exhaust
// the stack (a std::regex here recursed once a character; found by a 30,000-character header).
inline bool is_table_header(std::string_view line) {
  std::size_t i = 0;
  const auto spaces = [&] {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
  };
  const auto bare = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; };
  spaces();
  if (i == line.size() || line[i] != '[') return false;
  ++i;
  const bool array = i < line.size() && line[i] == '[';
  if (array) ++i;
  for (bool first = true;; first = false) {
    spaces();
    if (!first) {
      if (i == line.size() || line[i] != '.') break;
      ++i;
      spaces();
    }
    if (i == line.size()) return false;
    if (line[i] == '"' || line[i] == '\'') {
      const auto close = line.find(line[i], i + 1);
      if (close == std::string_view::npos) return false;
      i = close + 1;
    } else {
      const std::size_t start = i;
      while (i < line.size() && bare(line[i])) ++i;
      if (i == start) return false;
    }
  }
  for (int k = 0; k < (array ? 2 : 1); ++k) {
    if (i == line.size() || line[i] != ']') return false;
    ++i;
  }
  spaces();
  return i == line.size() || line[i] == '#' || (line[i] == '\r' && i + 1 == line.size());
}

inline std::string toml_pre_check(std::string_view s) {
  std::size_t line_no = 1;
  char quote = 0;          // inside a string: its quote character
  bool multi = false;      // a """ or \'\'\' string
  bool comment = false;
  int depth = 0, depth_at_line_start = 0;  // [ ] nesting of values (a multi-line array's rows start with '[')
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '\n') {
      if (!quote || multi) {
        const std::string_view line = s.substr(line_start, i - line_start);
        const auto first = line.find_first_not_of(" \t");
        if (!quote && depth_at_line_start == 0 && first != std::string_view::npos && line[first] == '[' &&
            !is_table_header(line))
          return fmt::format("not valid TOML at line {}: '{}' is not a table header ([name] or [a.b], names of letters, digits, _ and -)",
                             line_no, line);
      }
      ++line_no, line_start = i + 1, comment = false;
      if (!quote) depth_at_line_start = depth;
      if (quote && !multi) quote = 0;  // an unterminated one-line string: toml++ reports it
      continue;
    }
    if (comment) continue;
    if (quote) {
      if (c == '\\' && quote == '"') ++i;
      else if (c == quote && (!multi || s.substr(i, 3) == std::string(3, quote))) {
        if (multi) i += 2;
        quote = 0, multi = false;
      }
      continue;
    }
    if (c == '#') comment = true;
    else if (c == '[') ++depth;
    else if (c == ']') depth = std::max(0, depth - 1);
    else if (c == '"' || c == '\'') {
      quote = c;
      multi = s.substr(i, 3) == std::string(3, c);
      if (multi) i += 2;
    } else if (static_cast<unsigned char>(c) >= 0x80) {
      return fmt::format("not valid TOML at line {}: a non-ASCII byte (0x{:02x}) outside a string or comment; keys and values are "
                         "ASCII, text goes in quotes", line_no, static_cast<unsigned char>(c));
    }
  }
  return "";
}

// Parses TOML text, a parse error becoming a clumpkit::Error with the line; `origin` (a file's
// path, or what the text came from) starts every message. The text must be UTF-8 and pass the
// pre-checks above.
inline toml::table parse_toml_text(const std::string& text, const std::string& origin) {
  if (const auto bad = first_bad_text_byte(text); bad != std::string_view::npos) {
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(bad), '\n');
    throw Error(fmt::format("{}: line {} holds a byte that is not UTF-8 text (0x{:02x}); a config is plain text, "
                            "save it as UTF-8", origin, line, static_cast<unsigned char>(text[bad])));
  }
  if (const std::string wrong = toml_pre_check(text); !wrong.empty()) throw Error(fmt::format("{}: {}", origin, wrong));
  try {
    return toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    throw Error(fmt::format("{}: not valid TOML at line {}: {}", origin, e.source().begin.line, std::string(e.description())));
  }
}

// One config value as TOML text, "[SECTION]\nKEY = value", for the readers' with_*_value: `key`
// must be SECTION.KEY (an error names `origin`, the kind of config and an example key otherwise).
inline std::string single_value_toml(const std::string& key, double value, const std::string& origin, const std::string& kind,
                                     const std::string& example) {
  const std::size_t dot = key.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == key.size() || key.find('.', dot + 1) != std::string::npos ||
      key.find_first_of(" \t\n\"'=[]#") != std::string::npos)
    throw Error(fmt::format("{}: '{}' is not a {} key; give SECTION.KEY ({})", origin, key, kind, example));
  return fmt::format("[{}]\n{} = {:.17g}\n", key.substr(0, dot), key.substr(dot + 1), value);
}

// Parses a TOML file. The file must be a regular file of at most 1 MB of UTF-8 text; it becomes
// one of the command's protected inputs.
inline toml::table parse_toml(const std::string& path) {
  return parse_toml_text(read_input_file(path, 1u << 20, "TOML file"), path);
}

// The ways into a config of kind `Config`, each read by its reader `from` over `base`: a file,
// a text (`origin` names it in errors), and `base` with one SECTION.KEY set to a value (a design
// point of a campaign; `kind` and `example` for the error of a malformed key).
template <class Config>
using ConfigReader = Config (*)(const toml::table& root, const Reader& r, const Config& base);

template <class Config>
Config config_from_file(ConfigReader<Config> from, const std::filesystem::path& path, const Config& base) {
  return from(parse_toml(path.string()), Reader{path.string()}, base);
}

template <class Config>
Config config_from_text(ConfigReader<Config> from, const std::string& text, const std::string& origin, const Config& base) {
  return from(parse_toml_text(text, origin), Reader{origin}, base);
}

template <class Config>
Config config_with_value(ConfigReader<Config> from, const Config& base, const std::string& key, double value,
                         const std::string& origin, const std::string& kind, const std::string& example) {
  return config_from_text(from, single_value_toml(key, value, origin, kind, example), origin, base);
}

}  // namespace clumpkit::dem
