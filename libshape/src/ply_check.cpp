// A PLY file's header and body checked against each other before assimp reads it (ply_check.hpp).
// The walk reads the body as assimp's PLY reader does (Ply/PlyParser.cpp, assimp 5.2): in ASCII
// one element instance per line, its properties as whitespace-separated numbers parsed one after
// the other; in binary the properties packed in the header's order and byte order.
#include "ply_check.hpp"

#include "clumpkit/error.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

namespace clumpkit::shape {
namespace {

enum class Kind { signed_int, unsigned_int, real };
struct Type {
  Kind kind = Kind::real;
  int bytes = 4;
};
struct Property {
  bool list = false;
  Type count, item;  // count: a list's length type
};
struct Element {
  std::string name;
  double count = 0;
  std::vector<Property> properties;
};
struct Header {
  enum class Format { ascii, binary_little_endian, binary_big_endian } format = Format::ascii;
  std::vector<Element> elements;
  std::size_t body = 0;  // the byte after the end_header line
  int lines = 0;         // the header's lines
  bool crlf = false;     // the end_header line ends in CR LF
};

const std::map<std::string, Type>& types() {
  static const std::map<std::string, Type> t = {
      {"char", {Kind::signed_int, 1}},   {"int8", {Kind::signed_int, 1}},     {"uchar", {Kind::unsigned_int, 1}},
      {"uint8", {Kind::unsigned_int, 1}}, {"short", {Kind::signed_int, 2}},   {"int16", {Kind::signed_int, 2}},
      {"ushort", {Kind::unsigned_int, 2}}, {"uint16", {Kind::unsigned_int, 2}}, {"int", {Kind::signed_int, 4}},
      {"int32", {Kind::signed_int, 4}},  {"uint", {Kind::unsigned_int, 4}},   {"uint32", {Kind::unsigned_int, 4}},
      {"float", {Kind::real, 4}},        {"float32", {Kind::real, 4}},        {"double", {Kind::real, 8}},
      {"float64", {Kind::real, 8}}};
  return t;
}

std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> w;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) w.push_back(line.substr(start, i - start));
  }
  return w;
}

// One line of a PLY header: "ply" first, then format, comment, obj_info, element NAME COUNT,
// property TYPE NAME, property list TYPE TYPE NAME, end_header; printable ASCII only.
bool header_line_ok(const std::string& line, int n) {
  for (const char c : line)
    if (c < 32 || c > 126) return false;
  const auto w = words(line);
  if (n == 0) return w.size() == 1 && w[0] == "ply";
  if (w.empty()) return false;
  const auto is_type = [](const std::string& t) { return types().count(t) > 0; };
  const auto count = [](const std::string& t) { return !t.empty() && t.find_first_not_of("0123456789") == std::string::npos; };
  if (w[0] == "comment" || w[0] == "obj_info") return true;
  if (w[0] == "end_header") return w.size() == 1;
  if (w[0] == "format")
    return w.size() == 3 && (w[1] == "ascii" || w[1] == "binary_little_endian" || w[1] == "binary_big_endian") &&
           w[2] == "1.0";
  if (w[0] == "element") return w.size() == 3 && count(w[2]);
  if (w[0] == "property")
    return (w.size() == 3 && is_type(w[1])) || (w.size() == 5 && w[1] == "list" && is_type(w[2]) && is_type(w[3]));
  return false;
}

Header read_header(const std::filesystem::path& path, const std::string& text) {
  Header h;
  std::size_t pos = 0;
  for (int n = 0; n < 200 && pos < text.size(); ++n) {
    const std::size_t eol = text.find('\n', pos);
    std::string line = text.substr(pos, eol == std::string::npos ? std::string::npos : eol - pos);
    pos = eol == std::string::npos ? text.size() : eol + 1;
    const bool cr = !line.empty() && line.back() == '\r';
    if (cr) line.pop_back();
    // The header's grammar is checked before assimp reads the file: found by fuzzing
    // (fuzz/corpus/mesh/ply-garbled-header.ply), a garbled header line corrupts assimp's heap.
    if (!header_line_ok(line, n))
      throw Error(fmt::format("'{}': PLY header line {} ('{}') is not a PLY header line; the file is corrupt",
                              path.string(), n + 1, line.substr(0, 60)));
    const auto w = words(line);
    if (w[0] == "format")
      h.format = w[1] == "ascii" ? Header::Format::ascii
                 : w[1] == "binary_little_endian" ? Header::Format::binary_little_endian
                                                  : Header::Format::binary_big_endian;
    if (w[0] == "element") h.elements.push_back({w[1], std::strtod(w[2].c_str(), nullptr), {}});  // inf past a double: refused below
    if (w[0] == "property") {
      if (h.elements.empty())
        throw Error(fmt::format("'{}': PLY header line {} states a property before any element; the file is corrupt",
                                path.string(), n + 1));
      h.elements.back().properties.push_back(w[1] == "list" ? Property{true, types().at(w[2]), types().at(w[3])}
                                                            : Property{false, {}, types().at(w[1])});
    }
    if (w[0] == "end_header") {
      h.body = pos;
      h.lines = n + 1;
      h.crlf = cr;
      return h;
    }
  }
  // Found by fuzzing (fuzz/corpus/mesh/ply-no-end-header.ply): without its end_header line,
  // assimp's PLY reader reads on at the end of the file for ever.
  throw Error(fmt::format("'{}': the PLY header has no end_header line within its first 200 lines; the file is "
                          "corrupt or not a PLY file", path.string()));
}

// True when `t` is one whole number of `type` as assimp parses it (strtoul10, strtol10,
// fast_atoreal_move), so that its parse ends where the word ends; `value` is its value.
bool number_of_type(const std::string& t, Kind kind, double& value) {
  std::size_t i = 0;
  if (kind != Kind::unsigned_int && i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
  const auto digits = [&] {
    const std::size_t start = i;
    while (i < t.size() && t[i] >= '0' && t[i] <= '9') ++i;
    return i > start;
  };
  if (kind == Kind::real) {
    std::string rest = t.substr(i);
    for (auto& c : rest) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (rest == "nan" || rest == "inf" || rest == "infinity") {
      value = std::strtod(t.c_str(), nullptr);
      return true;
    }
    const bool whole = digits();
    if (i < t.size() && t[i] == '.') {  // assimp reads a point only when a digit follows it
      ++i;
      if (!digits()) return false;
    } else if (!whole) {
      return false;
    }
    if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
      ++i;
      if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
      if (!digits()) return false;
    }
  } else if (!digits()) {
    return false;
  }
  if (i != t.size()) return false;
  value = std::strtod(t.c_str(), nullptr);
  return true;
}

[[noreturn]] void truncated(const std::filesystem::path& path, const Element& e) {
  throw Error(fmt::format("'{}' is truncated or corrupt: it ends before the {:.0f} '{}' elements its header states; "
                          "re-export it", path.string(), e.count, e.name));
}

// A list's length: a whole number from 0 to `most`.
bool list_length_ok(double n, double most) { return n >= 0 && n <= most && n == std::floor(n); }

void check_ascii_body(const std::filesystem::path& path, const std::string& text, const Header& h) {
  std::size_t pos = h.body;
  int line_no = h.lines;
  for (const auto& e : h.elements)
    for (double i = 0; i < e.count; ++i) {
      if (pos >= text.size()) truncated(path, e);
      const std::size_t eol = text.find('\n', pos);
      std::string line = text.substr(pos, eol == std::string::npos ? std::string::npos : eol - pos);
      pos = eol == std::string::npos ? text.size() : eol + 1;
      ++line_no;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      for (const char c : line)
        if ((c >= 0 && c < 32 && c != '\t') || c == 127)
          throw Error(fmt::format("'{}' line {}: byte {:#04x} is not text; the file is corrupt, re-export it", path.string(),
                                  line_no, static_cast<unsigned char>(c)));
      const auto w = words(line);
      // One instance a line: assimp skips one blank line, not more, so a blank line shifts what it reads.
      if (w.empty())
        throw Error(fmt::format("'{}' line {} is blank where a '{}' element should be; the file is corrupt, re-export it",
                                path.string(), line_no, e.name));
      std::size_t k = 0;
      const auto next = [&](const Type& t, const char* what) {
        if (k >= w.size())
          throw Error(fmt::format("'{}' line {} holds {} numbers, fewer than a '{}' element's properties need; the file "
                                  "is corrupt or truncated, re-export it", path.string(), line_no, w.size(), e.name));
        double v = 0;
        if (!number_of_type(w[k], t.kind, v))
          throw Error(fmt::format("'{}' line {}: '{}' is not a {} of the type the header states; the file is corrupt, "
                                  "re-export it", path.string(), line_no, w[k].substr(0, 40), what));
        ++k;
        return v;
      };
      for (const auto& p : e.properties) {
        if (!p.list) {
          next(p.item, "number");
          continue;
        }
        const double n = next(p.count, "list length");
        // Found by fuzzing: assimp allocates a list's items before it reads them.
        if (!list_length_ok(n, static_cast<double>(w.size() - k)))
          throw Error(fmt::format("'{}' line {}: a list of {} items, but the line holds {} more numbers; the file is "
                                  "corrupt, re-export it", path.string(), line_no, w[k - 1].substr(0, 40), w.size() - k));
        for (double j = 0; j < n; ++j) next(p.item, "number");
      }
    }
}

void check_binary_body(const std::filesystem::path& path, const std::string& text, const Header& h) {
  const bool big = h.format == Header::Format::binary_big_endian;
  std::size_t pos = h.body;
  const auto read = [&](const Type& t, const Element& e) {
    if (text.size() - pos < static_cast<std::size_t>(t.bytes)) truncated(path, e);
    unsigned char b[8];
    for (int j = 0; j < t.bytes; ++j) b[j] = static_cast<unsigned char>(text[pos + (big ? t.bytes - 1 - j : j)]);
    pos += t.bytes;
    std::uint64_t u = 0;
    for (int j = t.bytes - 1; j >= 0; --j) u = (u << 8) | b[j];
    if (t.kind == Kind::unsigned_int) return static_cast<double>(u);
    if (t.kind == Kind::signed_int) {
      const int shift = 64 - 8 * t.bytes;
      return static_cast<double>(static_cast<std::int64_t>(u << shift) >> shift);
    }
    if (t.bytes == 4) {
      float f;
      const auto u32 = static_cast<std::uint32_t>(u);
      std::memcpy(&f, &u32, 4);
      return static_cast<double>(f);
    }
    double d;
    std::memcpy(&d, &u, 8);
    return d;
  };
  for (const auto& e : h.elements)
    for (double i = 0; i < e.count; ++i)
      for (const auto& p : e.properties) {
        if (!p.list) {
          read(p.item, e);
          continue;
        }
        const std::size_t at = pos;
        const double n = read(p.count, e);
        const double left = static_cast<double>(text.size() - pos) / p.item.bytes;
        if (!list_length_ok(n, left))
          throw Error(fmt::format("'{}' byte {}: a '{}' list of {} items, more than the {:.0f} the rest of the file holds; "
                                  "the file is corrupt or truncated, re-export it", path.string(), at, e.name, n,
                                  std::floor(left)));
        pos += static_cast<std::size_t>(n) * p.item.bytes;
      }
}

}  // namespace

void check_stated_counts(const std::filesystem::path& path, double vertices, double faces, double least_bytes,
                         std::uintmax_t size) {
  if (least_bytes > static_cast<double>(size))
    throw Error(fmt::format("'{}' is corrupt or truncated: its header states {:.0f} vertices and {:.0f} faces (at least "
                            "{:.0f} bytes), but the file has {} bytes; re-export it",
                            path.string(), vertices, faces, least_bytes, size));
}

void check_ply(const std::filesystem::path& path, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.size() != size) throw Error(fmt::format("cannot read '{}': it changed while being read", path.string()));
  const Header h = read_header(path, text);
  const bool binary = h.format != Header::Format::ascii;
  // The counts checked against the bytes first: a vertex needs at least 12 bytes in binary (three floats) and 6 in
  // text ("0 0 0\n"), a face 4 in binary (a count and three indices of one byte) and 8 in text.
  double vertices = 0, faces = 0;
  for (const auto& e : h.elements) {
    if (e.name == "vertex") vertices = e.count;
    if (e.name == "face") faces = e.count;
  }
  check_stated_counts(path, vertices, faces, vertices * (binary ? 12 : 6) + faces * (binary ? 4 : 8), size);
  for (const auto& e : h.elements) {
    if (e.count > 0 && e.properties.empty())
      throw Error(fmt::format("'{}': the PLY header states {:.0f} '{}' elements without properties; the file is corrupt, "
                              "re-export it", path.string(), e.count, e.name));
    if (e.count > static_cast<double>(size)) truncated(path, e);  // each element takes a byte at least
  }
  // assimp starts a binary body one byte after end_header's first line-end byte: with CR LF it
  // would read the LF as data.
  if (binary && h.crlf)
    throw Error(fmt::format("'{}': a binary PLY whose header lines end in CR LF, which assimp misreads; re-export it "
                            "with LF line ends", path.string()));
  if (binary) check_binary_body(path, text, h);
  else check_ascii_body(path, text, h);
}

}  // namespace clumpkit::shape
