#include "clumpkit/shape/clump_import.hpp"

#include "clumpkit/atomic_file.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/input_file.hpp"
#include "clumpkit/value_text.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <fstream>
#include <map>
#include <sstream>

namespace clumpkit::shape {
namespace {

// The file's lines, read as every input is (read_input_file: a regular file, refused before
// reading when it is a pipe, a device, a directory or a loop of links).
std::vector<std::string> lines_of(const std::filesystem::path& path) {
  std::stringstream in(read_input_file(path, std::uintmax_t{256} << 20, "clump file of another code (a sphere list)"));
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) {
    if (!l.empty() && l.back() == '\r') l.pop_back();
    lines.push_back(l);
  }
  return lines;
}

std::string strip_comment(const std::string& l) { return l.substr(0, l.find('#')); }

bool blank(const std::string& l) { return l.find_first_not_of(" \t") == std::string::npos; }

// Why a field is not a number, or "" when it is one (stored in x).
std::string number_of(const std::string& field, double& x) {
  const NumberText n = read_number(field);
  x = n.value;
  return n.why;
}

// Parses `count` numbers from the fields of a line; false if there are fewer or one is not a number.
bool numbers(const std::vector<std::string>& f, std::size_t from, std::size_t count, std::vector<double>& out) {
  out.assign(count, 0);
  if (f.size() < from + count) return false;
  for (std::size_t i = 0; i < count; ++i)
    if (!number_of(f[from + i], out[i]).empty()) return false;
  return true;
}

// Why `numbers` failed on a line that should hold `count` numbers, for the error.
std::string why_not_numbers(const std::vector<std::string>& f, std::size_t from, std::size_t count) {
  if (f.size() < from + count) return fmt::format("{} field{} where {} are needed", f.size(), f.size() == 1 ? "" : "s", from + count);
  double x = 0;
  for (std::size_t i = from; i < from + count; ++i)
    if (const std::string why = number_of(f[i], x); !why.empty()) return why;
  return "";
}

std::vector<std::string> fields(const std::string& l, char sep) {
  std::vector<std::string> f;
  if (sep == ',') {
    std::stringstream ss(l);
    for (std::string x; std::getline(ss, x, ',');) {
      const auto a = x.find_first_not_of(" \t"), b = x.find_last_not_of(" \t");
      f.push_back(a == std::string::npos ? "" : x.substr(a, b - a + 1));
    }
  } else {
    std::stringstream ss(l);
    for (std::string x; ss >> x;) f.push_back(x);
  }
  return f;
}

Sphere checked(const std::vector<double>& v, double scale, const std::string& where) {
  for (double x : v)
    if (!std::isfinite(x)) throw Error(where + ": a value is not finite");
  if (!(v[3] > 0)) throw Error(fmt::format("{}: radius {} must be positive", where, v[3]));
  return {{v[0] * scale, v[1] * scale, v[2] * scale}, v[3] * scale};
}

// The hint for a header or line that looks separated by something other than `sep`.
std::string separator_hint(const std::string& l, char sep) {
  for (const char other : {';', '\t', ','})
    if (other != sep && l.find(other) != std::string::npos)
      return fmt::format(" (it looks {}-separated; clumpkit reads {})", other == '\t' ? "tab" : fmt::format("'{}'", other),
                         sep == ',' ? "commas" : "whitespace");
  return "";
}

// A count or an id of a sphere list (LAMMPS atom ids and counts, LIGGGHTS atom types): a whole
// number from 1 to 1e9 (found by fuzzing: 399999999999 overflowed the int).
bool whole_from_one(double x) { return x >= 1 && x <= 1e9 && x == std::floor(x); }

bool whole_from_one(const std::string& field) {
  double x = 0;
  return number_of(field, x).empty() && whole_from_one(x);
}

ImportedSpheres columns(const std::vector<std::string>& lines, const std::string& name, char sep, double scale,
                        bool header_allowed, bool yade) {
  ImportedSpheres out;
  std::vector<double> v;
  std::string clump_id;
  std::vector<std::size_t> order{0, 1, 2, 3};  // the columns of x, y, z, r
  bool header_seen = false, typed = false;
  const std::string expected = "x y z r" + std::string(yade ? " clumpId" : "") + (sep == ',' ? " separated by commas" : "");
  const std::size_t width = yade ? 5 : 4;  // columns a line of the format holds
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string l = strip_comment(lines[i]);
    if (blank(l)) continue;
    auto f = fields(l, sep);
    const std::string where = fmt::format("{} line {}", name, i + 1);
    if (!header_seen && !numbers(f, 0, 4, v)) {
      if (header_allowed && out.spheres.empty()) {  // a header names the columns, in any order
        header_seen = true;
        for (std::size_t k = 0; k < 4; ++k) {
          const char* want[] = {"x", "y", "z", "r"};
          std::size_t at = f.size();
          for (std::size_t c = 0; c < f.size(); ++c) {
            std::string n = f[c];
            for (auto& ch : n) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
            if (n == want[k] || (k == 3 && n == "radius")) {
              if (at != f.size()) throw Error(fmt::format("{}: the header '{}' names column '{}' twice", where, l, want[k]));
              at = c;
            }
          }
          if (at == f.size())
            throw Error(fmt::format("{}: the header '{}' has no column '{}'{}; name the columns x, y, z, r (any order)",
                                    where, l, want[k], separator_hint(l, sep)));
          order[k] = at;
        }
        continue;
      }
      throw Error(fmt::format("{}: expected {}: {}{}", where, expected, why_not_numbers(f, 0, 4), separator_hint(l, sep)));
    }
    if (header_seen) {
      std::vector<std::string> picked;
      for (std::size_t k : order) {
        if (k >= f.size()) throw Error(where + ": fewer columns than the header names");
        picked.push_back(f[k]);
      }
      if (!numbers(picked, 0, 4, v)) throw Error(fmt::format("{}: expected numbers under x, y, z, r: {}", where, why_not_numbers(picked, 0, 4)));
    } else if (f.size() > width && !(sep == ' ' && !yade && f.size() == 5)) {
      throw Error(fmt::format("{}: {} columns where the format has {} ({}){}", where, f.size(), width, expected,
                              sep == ',' ? "; a header line naming x, y, z, r picks those columns out of more" : ""));
    }
    if (yade) {
      if (f.size() < 5) throw Error(where + ": a Yade textClumps line has 5 columns, x y z r clumpId");
      if (clump_id.empty()) clump_id = f[4];
      if (f[4] != clump_id)
        throw Error(fmt::format("{}: the file holds more than one clump (ids {} and {}); split it, one clump per file",
                                where, clump_id, f[4]));
    } else if (sep == ' ' && f.size() == 5) {  // LIGGGHTS: a 5th column is the sphere's atom type
      if (!whole_from_one(f[4]))
        throw Error(fmt::format("{}: the fifth column '{}' is not an atom type (a whole number from 1); a LIGGGHTS spheres "
                                "line is x y z r [type]",
                                where, f[4]));
      typed = true;
    }
    out.spheres.push_back(checked(v, scale, where));
  }
  if (typed)
    out.notes.push_back("the file's fifth column (per-sphere atom types, for LIGGGHTS' spheres_different_types) is not "
                        "kept: a clumpkit clump is one material, and its exports give every sphere one type");
  return out;
}

// A LAMMPS atom id: a whole number from 1.
int atom_id(double v, const std::string& where) {
  if (!whole_from_one(v))
    throw Error(fmt::format("{}: atom id {:g} is not a whole number from 1 to 1e9", where, v));
  return static_cast<int>(v);
}

// LAMMPS molecule file: header lines ("N atoms" among them), then sections "Coords" and
// "Diameters" (keyword line, a skipped line, N rows "id values", ids 1 to N, each once), as
// LAMMPS' own reader requires them.
ImportedSpheres lammps_molecule(const std::vector<std::string>& lines, const std::string& name, double scale) {
  std::map<int, Eigen::Vector3d> coords;
  std::map<int, double> diameters;
  std::optional<double> atoms;  // the header's count
  std::string section;
  std::vector<double> v;
  for (std::size_t i = 1; i < lines.size(); ++i) {  // the first line is a title
    const std::string l = strip_comment(lines[i]);
    if (blank(l)) continue;
    const auto f = fields(l, ' ');
    if (f.size() == 1 && !numbers(f, 0, 1, v)) {
      section = f[0];
      continue;
    }
    const std::string where = fmt::format("{} line {}", name, i + 1);
    if (section.empty() && f.size() == 2 && f[1] == "atoms") {
      if (!numbers(f, 0, 1, v) || !whole_from_one(v[0]))
        throw Error(fmt::format("{}: the header '{}' must give a whole number of atoms from 1", where, l));
      atoms = v[0];
      continue;
    }
    const auto row = [&](std::size_t values, const char* form, auto& into, const auto& value) {
      if (!numbers(f, 0, values + 1, v))
        throw Error(fmt::format("{}: a {} row is: {} ({})", where, section, form, why_not_numbers(f, 0, values + 1)));
      if (f.size() > values + 1) throw Error(fmt::format("{}: a {} row is: {} ({} fields)", where, section, form, f.size()));
      const int id = atom_id(v[0], where);
      if (atoms && id > *atoms)
        throw Error(fmt::format("{}: atom id {} in {}, and the header says {:g} atoms (ids 1 to {:g})", where, id, section, *atoms, *atoms));
      if (!into.emplace(id, value()).second)
        throw Error(fmt::format("{}: atom id {} appears twice in {}; each atom has one row", where, id, section));
    };
    if (section == "Coords") row(3, "id x y z", coords, [&] { return Eigen::Vector3d(v[1], v[2], v[3]); });
    else if (section == "Diameters") row(1, "id diameter", diameters, [&] { return v[1]; });
  }
  if (coords.empty()) throw Error(name + ": no Coords section; is it a LAMMPS molecule file?");
  if (!atoms) throw Error(name + ": no 'N atoms' header line (LAMMPS needs it before the sections)");
  if (coords.size() != *atoms)
    throw Error(fmt::format("{}: the header says {:g} atoms and the Coords section holds {}", name, *atoms, coords.size()));
  ImportedSpheres out;
  for (const auto& [id, c] : coords) {
    if (!diameters.count(id)) throw Error(fmt::format("{}: atom {} has no diameter (Diameters section)", name, id));
    out.spheres.push_back(checked({c.x(), c.y(), c.z(), 0.5 * diameters[id]}, scale, fmt::format("{} atom {}", name, id)));
  }
  return out;
}

}  // namespace

std::vector<std::string> import_format_names() { return {"liggghts", "lammps", "yade", "csv"}; }

ImportFormat parse_import_format(const std::string& name) {
  if (name == "liggghts") return ImportFormat::liggghts;
  if (name == "lammps") return ImportFormat::lammps;
  if (name == "yade") return ImportFormat::yade;
  if (name == "csv") return ImportFormat::csv;
  throw Error(fmt::format("unknown import format '{}'; use liggghts, lammps, yade or csv", name));
}

ImportedSpheres import_spheres(const std::filesystem::path& path, ImportFormat format, LengthUnit unit) {
  const auto lines = lines_of(path);
  const std::string name = fmt::format("'{}'", path.string());
  const double s = metres_per(unit);
  ImportedSpheres out;
  switch (format) {
    case ImportFormat::liggghts: out = columns(lines, name, ' ', s, false, false); break;
    case ImportFormat::yade: out = columns(lines, name, ' ', s, false, true); break;
    case ImportFormat::csv: out = columns(lines, name, ',', s, true, false); break;
    case ImportFormat::lammps: out = lammps_molecule(lines, name, s); break;
  }
  if (out.spheres.empty()) throw Error(name + " holds no spheres");
  return out;
}

StatedMass lammps_molecule_mass(const std::filesystem::path& path, LengthUnit unit) {
  const auto lines = lines_of(path);
  std::vector<double> v;
  for (std::size_t i = 1; i < lines.size(); ++i) {  // header lines come before the first section
    const auto f = fields(strip_comment(lines[i]), ' ');
    if (f.size() == 1 && !numbers(f, 0, 1, v)) break;  // a section keyword: the header is over
    if (f.size() != 2 || f[1] != "mass") continue;
    const std::string where = fmt::format("'{}' line {}", path.string(), i + 1);
    if (!numbers(f, 0, 1, v) || !std::isfinite(v[0]) || !(v[0] > 0))
      throw Error(where + ": the mass header must be a positive number, `M mass`");
    if (unit == LengthUnit::m) return {v[0], fmt::format("mass {} kg from the molecule file's header (units si)", v[0])};
    if (unit == LengthUnit::cm)
      return {v[0] * 1e-3, fmt::format("mass {} g from the molecule file's header (units cgs)", v[0])};
    return {std::nullopt, fmt::format("the molecule file's mass header ({}) is not used: no LAMMPS unit style has "
                                      "lengths in {}; give --density",
                                      v[0], to_string(unit))};
  }
  return {std::nullopt, "the molecule file has no mass header line"};
}

}  // namespace clumpkit::shape
