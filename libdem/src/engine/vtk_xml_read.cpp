// The point arrays of a VTK XML PolyData or UnstructuredGrid file, read as VTK's own readers
// read it (vtkXMLDataParser): expat for the XML, base64 and zlib for the binary blocks.
#include "engine/vtk_xml_read.hpp"

#include "clumpkit/error.hpp"

#include <expat.h>
#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string_view>

namespace clumpkit::dem {
namespace {

constexpr std::uint64_t max_array_bytes = std::uint64_t{8} << 30;  // 8 GiB: no pile's array is larger
// zlib's deflate expands a stream by at most 1032:1 (zlib.net, "Technical details"): a block that
// claims more than this from its compressed bytes is damaged, and is refused before it is allocated.
constexpr std::uint64_t zlib_max_ratio = 1032;

struct DataArray {  // one DataArray of a piece that the caller wants
  std::string name, type, format;
  int components = 1;
  std::uint64_t offset = 0;  // appended: from the '_' (in characters for base64, bytes for raw)
  bool points = false;       // the Points array
  std::string text;          // inline data (ascii, binary)
};

struct Piece {
  std::uint64_t points = 0;
  std::vector<DataArray> arrays;
};

struct Document {  // what the XML says, gathered by expat's callbacks
  std::string type, byte_order = "LittleEndian", header_type = "UInt32", compressor, encoding;
  bool version_0 = true, has_appended = false;
  std::vector<Piece> pieces;
  std::vector<std::string> stack;
  const std::set<std::string>* wanted = nullptr;
  std::optional<std::size_t> collecting;  // index into pieces.back().arrays of the DataArray being read
  std::size_t collect_depth = 0;
  bool points_seen = false;  // the piece's Points already gave its first DataArray
  std::string error;
  XML_Parser parser = nullptr;
};

const char* attribute(const XML_Char** attrs, const char* name) {
  for (int k = 0; attrs[k]; k += 2)
    if (std::strcmp(attrs[k], name) == 0) return attrs[k + 1];
  return nullptr;
}

std::optional<std::uint64_t> whole_number(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

void fail(Document& d, std::string message) {
  if (d.error.empty()) d.error = std::move(message);
  XML_StopParser(d.parser, XML_FALSE);
}

void on_start(void* user, const XML_Char* element, const XML_Char** attrs) {
  auto& d = *static_cast<Document*>(user);
  d.stack.emplace_back(element);
  const std::string& e = d.stack.back();
  const std::size_t depth = d.stack.size();
  const auto number = [&](const char* name, std::uint64_t fallback) -> std::uint64_t {
    const char* v = attribute(attrs, name);
    if (!v) return fallback;
    const auto n = whole_number(v);
    if (!n) fail(d, fmt::format("<{}> has {}=\"{}\", not a whole number", e, name, v));
    return n.value_or(fallback);
  };
  if (depth == 1) {
    if (e != "VTKFile") return fail(d, fmt::format("the root element is <{}>, not <VTKFile>", e));
    if (const char* v = attribute(attrs, "type")) d.type = v;
    if (const char* v = attribute(attrs, "byte_order")) d.byte_order = v;
    if (const char* v = attribute(attrs, "compressor")) d.compressor = v;
    if (const char* v = attribute(attrs, "version")) d.version_0 = std::string_view(v).substr(0, 2) == "0.";
    // vtkXMLReader: files of version 0.x without header_type have 32-bit headers, as do later ones.
    if (const char* v = attribute(attrs, "header_type")) d.header_type = v;
  } else if (depth == 2 && e == "AppendedData") {
    d.has_appended = true;
    if (const char* v = attribute(attrs, "encoding")) d.encoding = v;
  } else if (depth == 3 && e == "Piece" && d.stack[1] == d.type) {
    d.pieces.emplace_back().points = number("NumberOfPoints", 0);
    d.points_seen = false;
  } else if (depth == 5 && e == "DataArray" && d.stack[2] == "Piece" && !d.pieces.empty()) {
    const bool points = d.stack[3] == "Points" && !d.points_seen;
    const char* name = attribute(attrs, "Name");
    const bool wanted = d.stack[3] == "PointData" && name && d.wanted->count(name);
    if (d.stack[3] == "Points") d.points_seen = true;
    if (!points && !wanted) return;
    DataArray a;
    a.points = points;
    a.name = points ? "Points" : name;
    if (const char* v = attribute(attrs, "type")) a.type = v;
    a.format = attribute(attrs, "format") ? attribute(attrs, "format") : "ascii";
    const std::uint64_t components = number("NumberOfComponents", 1);
    if (components < 1 || components > 64)
      return fail(d, fmt::format("the {} array has NumberOfComponents=\"{}\" (1 to 64 are read)", a.name, components));
    a.components = static_cast<int>(components);
    a.offset = number("offset", 0);
    if (a.format == "appended" && !attribute(attrs, "offset"))
      return fail(d, fmt::format("the appended {} array has no offset attribute", a.name));
    d.pieces.back().arrays.push_back(std::move(a));
    d.collecting = d.pieces.back().arrays.size() - 1;
    d.collect_depth = depth;
  }
}

void on_end(void* user, const XML_Char*) {
  auto& d = *static_cast<Document*>(user);
  if (d.collecting && d.stack.size() == d.collect_depth) d.collecting.reset();
  d.stack.pop_back();
}

void on_text(void* user, const XML_Char* s, int len) {
  auto& d = *static_cast<Document*>(user);
  // Only the DataArray's own text: an InformationKey inside it has text of its own.
  if (d.collecting && d.stack.size() == d.collect_depth) d.pieces.back().arrays[*d.collecting].text.append(s, static_cast<std::size_t>(len));
}

int base64_value(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

bool base64_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// The bytes of one block: held whole (inline, raw) or decoded from base64 as they are asked for.
// Base64 is decoded four characters at a time, each quantum on its own, because VTK encodes a
// compressed block's header and its data as two base64 runs, each padded with '='.
class BlockBytes {
 public:
  static BlockBytes whole(std::string_view bytes) {
    BlockBytes b;
    b.raw_ = bytes;
    return b;
  }
  static BlockBytes base64(std::string_view text) {
    BlockBytes b;
    b.text_ = text;
    b.encoded_ = true;
    return b;
  }
  // True when the first n bytes are there; decodes as far as it needs to (throws on a bad character).
  bool ensure(std::uint64_t n) {
    if (!encoded_) return n <= raw_.size();
    while (decoded_.size() < n && at_ < text_.size()) decode_quantum();
    return n <= decoded_.size();
  }
  // An upper bound on the bytes the block can hold: what sizes in its header may claim.
  std::uint64_t most() const { return encoded_ ? decoded_.size() + (text_.size() - at_) / 4 * 3 + 3 : raw_.size(); }
  const unsigned char* data() const {
    return reinterpret_cast<const unsigned char*>(encoded_ ? decoded_.data() : raw_.data());
  }

 private:
  void decode_quantum() {
    char q[4];
    int n = 0;
    while (n < 4 && at_ < text_.size()) {
      const char c = text_[at_++];
      if (!base64_space(c)) q[n++] = c;
    }
    if (n == 0) return;
    if (n == 1) throw Error("a base64 run ends in a single character (a truncated block)");
    int pad = 0;
    unsigned v = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = k < n ? q[k] : '=';
      int x = 0;
      if (c == '=' && k >= 2) ++pad;
      else if (pad > 0 || (x = base64_value(c)) < 0)
        throw Error(fmt::format("'{}' is not a base64 character in a binary block", c == '\0' ? std::string("\\0") : std::string(1, c)));
      v = v << 6 | static_cast<unsigned>(x);
    }
    const char bytes[3] = {static_cast<char>(v >> 16), static_cast<char>(v >> 8 & 0xff), static_cast<char>(v & 0xff)};
    decoded_.append(bytes, 3 - pad);
  }

  std::string_view raw_, text_;
  std::string decoded_;
  std::size_t at_ = 0;
  bool encoded_ = false;
};

struct Layout {  // how the file's binary blocks are laid out
  int header_bytes = 4;
  bool big_endian = false, compressed = false;
};

std::uint64_t read_word(const unsigned char* p, const Layout& l) {
  std::uint64_t v = 0;
  for (int k = 0; k < l.header_bytes; ++k) {
    const int shift = 8 * (l.big_endian ? l.header_bytes - 1 - k : k);
    v |= static_cast<std::uint64_t>(p[k]) << shift;
  }
  return v;
}

// One binary block (vtkXMLDataParser::ReadUncompressedData / ReadCompressedData): uncompressed,
// [byte count][data]; compressed, [blocks][block size][last block's size][each compressed size]
// and then the zlib streams one after the other.
std::string read_block(BlockBytes& b, const Layout& l) {
  const std::uint64_t hb = static_cast<std::uint64_t>(l.header_bytes);
  if (!l.compressed) {
    if (!b.ensure(hb)) throw Error("a binary block ends inside its header (a truncated file?)");
    const std::uint64_t n = read_word(b.data(), l);
    if (n > b.most() || !b.ensure(hb + n))
      throw Error(fmt::format("a binary block says it holds {} bytes and the file has fewer (a truncated file?)", n));
    return std::string(reinterpret_cast<const char*>(b.data() + hb), n);
  }
  if (!b.ensure(3 * hb)) throw Error("a compressed block ends inside its header (a truncated file?)");
  const std::uint64_t blocks = read_word(b.data(), l), block_size = read_word(b.data() + hb, l), last = read_word(b.data() + 2 * hb, l);
  if (blocks == 0) return {};
  if (blocks > b.most() / hb || !b.ensure((3 + blocks) * hb))
    throw Error(fmt::format("a compressed block says it has {} parts and the file holds fewer (a truncated file?)", blocks));
  if (block_size == 0 || last > block_size || block_size > max_array_bytes)
    throw Error(fmt::format("a compressed block has parts of {} bytes and a last part of {}: a damaged header", block_size, last));
  std::vector<std::uint64_t> sizes(blocks);
  std::uint64_t packed = 0;
  for (std::uint64_t k = 0; k < blocks; ++k) {
    sizes[k] = read_word(b.data() + (3 + k) * hb, l);
    if (sizes[k] > b.most()) throw Error("a compressed part is larger than the file (a truncated file?)");
    packed += sizes[k];
  }
  const std::uint64_t start = (3 + blocks) * hb;
  if (packed > b.most() || !b.ensure(start + packed)) throw Error("the compressed data end before their header says (a truncated file?)");
  if (blocks - 1 > max_array_bytes / block_size) throw Error("a compressed array larger than 8 GiB");
  const std::uint64_t unpacked = (blocks - 1) * block_size + (last ? last : block_size);
  if (unpacked > max_array_bytes) throw Error("a compressed array larger than 8 GiB");
  if (unpacked > zlib_max_ratio * packed + 64 * blocks)
    throw Error(fmt::format("a compressed array says it unpacks {} bytes from {}: more than zlib can hold (a damaged file)", unpacked, packed));
  std::string out(unpacked, '\0');
  std::uint64_t from = start, to = 0;
  for (std::uint64_t k = 0; k < blocks; ++k) {
    const std::uint64_t want = k + 1 < blocks || last == 0 ? block_size : last;
    uLongf got = static_cast<uLongf>(want);
    const int rc = uncompress(reinterpret_cast<Bytef*>(out.data() + to), &got, b.data() + from, static_cast<uLong>(sizes[k]));
    if (rc != Z_OK || got != want)
      throw Error(fmt::format("part {} of a zlib-compressed array does not unpack to its {} bytes ({})", k + 1, want,
                              rc == Z_OK ? "a short part" : zError(rc)));
    from += sizes[k];
    to += want;
  }
  return out;
}

template <class T>
void append_values(std::string_view bytes, bool swap, std::vector<double>& out) {
  for (std::size_t at = 0; at + sizeof(T) <= bytes.size(); at += sizeof(T)) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, bytes.data() + at, sizeof(T));
    if (swap) std::reverse(b, b + sizeof(T));
    T v;
    std::memcpy(&v, b, sizeof(T));
    out.push_back(static_cast<double>(v));
  }
}

std::vector<double> values_of(std::string_view bytes, const std::string& type, bool big_endian) {
  const bool swap = big_endian != (std::endian::native == std::endian::big);
  std::vector<double> v;
  const auto typed = [&]<class T>(T) {
    if (bytes.size() % sizeof(T) != 0) throw Error(fmt::format("{} bytes are not a whole number of {} values", bytes.size(), type));
    v.reserve(bytes.size() / sizeof(T));
    append_values<T>(bytes, swap, v);
  };
  if (type == "Float64") typed(double{});
  else if (type == "Float32") typed(float{});
  else if (type == "Int8") typed(std::int8_t{});
  else if (type == "UInt8") typed(std::uint8_t{});
  else if (type == "Int16") typed(std::int16_t{});
  else if (type == "UInt16") typed(std::uint16_t{});
  else if (type == "Int32") typed(std::int32_t{});
  else if (type == "UInt32") typed(std::uint32_t{});
  else if (type == "Int64") typed(std::int64_t{});
  else if (type == "UInt64") typed(std::uint64_t{});
  else throw Error(fmt::format("type \"{}\" is not a number type VTK writes (Float32/64, [U]Int8/16/32/64)", type));
  return v;
}

std::vector<double> ascii_values(const std::string& text) {
  std::vector<double> v;
  const char *p = text.data(), *end = p + text.size();
  while (true) {
    while (p != end && base64_space(*p)) ++p;
    if (p == end) break;
    double x = 0;
    const auto [next, ec] = std::from_chars(p, end, x);
    if (ec != std::errc() || (next != end && !base64_space(*next)))
      throw Error(fmt::format("'{}' is not a number", std::string(p, std::min<std::size_t>(20, static_cast<std::size_t>(end - p)))));
    v.push_back(x);
    p = next;
  }
  return v;
}

}  // namespace

namespace {

Error file_error(const std::filesystem::path& path, const std::string& what) {
  return Error(fmt::format("'{}': {}", path.string(), what));
}

// The file split where its raw appended data begin: raw appended data are bytes, not XML, so
// expat reads the file up to the '_' that begins them (`xml`, closed again in `head`).
struct SplitFile {
  std::string_view xml, blob;
  std::string head;
};

SplitFile split_appended(const std::string& text, const std::filesystem::path& path) {
  SplitFile f;
  f.xml = text;
  const auto at = text.find("<AppendedData");
  if (at == std::string::npos) return f;
  const auto close = text.find('>', at);
  if (close == std::string::npos) throw file_error(path, "the file ends inside <AppendedData> (a truncated file?)");
  if (text[close - 1] == '/') return f;
  const auto underscore = text.find_first_not_of(" \t\r\n", close + 1);
  if (underscore == std::string::npos || text[underscore] != '_')
    throw file_error(path, "the appended data do not begin with '_' (a damaged file)");
  // Each block's sizes are in its header, so a cut through a block VTK's layout puts after the
  // wanted arrays would go unseen: the file must end as every VTK writer ends it.
  const auto last = text.find_last_not_of(" \t\r\n");
  const auto closing = text.rfind("</AppendedData>", last);
  if (last == std::string::npos || last < 9 || text.compare(last - 9, 10, "</VTKFile>") != 0 || closing == std::string::npos || closing < underscore ||
      text.find_first_not_of(" \t\r\n", closing + 15) != last - 9)
    throw file_error(path, "the file does not end with </AppendedData> </VTKFile> (a truncated file?)");
  f.head = text.substr(0, underscore) + "</AppendedData></VTKFile>";
  f.xml = f.head;
  f.blob = std::string_view(text).substr(underscore + 1);
  return f;
}

// The XML's elements and attributes (expat), the wanted arrays' text kept.
Document parse_document(std::string_view xml, const std::set<std::string>& wanted, const std::filesystem::path& path) {
  Document d;
  d.wanted = &wanted;
  XML_Parser parser = XML_ParserCreate(nullptr);
  if (!parser) throw file_error(path, "out of memory for the XML parser");
  d.parser = parser;
  XML_SetUserData(parser, &d);
  XML_SetElementHandler(parser, on_start, on_end);
  XML_SetCharacterDataHandler(parser, on_text);
  bool parsed = true;
  constexpr std::size_t chunk = std::size_t{1} << 28;  // XML_Parse takes an int length
  std::size_t at = 0;
  do {
    const std::size_t n = std::min(chunk, xml.size() - at);
    parsed = XML_Parse(parser, xml.data() + at, static_cast<int>(n), at + n == xml.size()) == XML_STATUS_OK;
    at += n;
  } while (parsed && at < xml.size());
  const std::string xml_error =
      parsed ? std::string() : fmt::format("line {}: {}", XML_GetCurrentLineNumber(parser), XML_ErrorString(XML_GetErrorCode(parser)));
  XML_ParserFree(parser);
  if (!d.error.empty()) throw file_error(path, d.error);
  if (!parsed) throw file_error(path, fmt::format("not a well-formed XML file ({}; a truncated file?)", xml_error));
  return d;
}

// The file's type, header size, byte order and compressor, as VTK writes them; else refused.
Layout layout_of(const Document& d, const std::filesystem::path& path) {
  if (d.type != "PolyData" && d.type != "UnstructuredGrid")
    throw file_error(path, fmt::format("a VTK file of type \"{}\"; the spheres are read from PolyData (.vtp) or UnstructuredGrid (.vtu){}", d.type,
                                       d.type.rfind("P", 0) == 0 ? ": a parallel file only names its pieces, give a piece file" : ""));
  Layout layout;
  if (d.header_type == "UInt64") layout.header_bytes = 8;
  else if (d.header_type != "UInt32") throw file_error(path, fmt::format("header_type \"{}\" (VTK writes UInt32 or UInt64)", d.header_type));
  if (d.byte_order == "BigEndian") layout.big_endian = true;
  else if (d.byte_order != "LittleEndian")
    throw file_error(path, fmt::format("byte_order \"{}\" (VTK writes LittleEndian or BigEndian)", d.byte_order));
  if (d.compressor == "vtkZLibDataCompressor") layout.compressed = true;
  else if (!d.compressor.empty())
    throw file_error(path, fmt::format("compressed with {}; zlib-compressed and uncompressed files are read (in ParaView: Save Data, "
                                       "Compressor Type ZLib or None)",
                                       d.compressor));
  if (d.has_appended && d.encoding != "raw" && d.encoding != "base64")
    throw file_error(path, fmt::format("appended data of encoding \"{}\" (VTK writes base64 or raw)", d.encoding));
  if (d.pieces.empty()) throw file_error(path, fmt::format("the {} has no <Piece>", d.type));
  return layout;
}

// The appended data as the arrays' offsets count them: the raw bytes, or the base64 text up to
// the closing tag.
struct Appended {
  std::string_view blob, base64_blob;
  bool raw = false;
};

// One array's values, from its ascii text, its inline base64 or the appended data.
std::vector<double> array_values(const DataArray& a, const Layout& layout, const Appended& app) {
  if (a.format == "ascii") return ascii_values(a.text);
  if (a.format == "binary") {
    BlockBytes b = BlockBytes::base64(a.text);
    return values_of(read_block(b, layout), a.type, layout.big_endian);
  }
  if (a.format == "appended") {
    if (app.blob.empty() && app.base64_blob.empty()) throw Error("the array is appended and the file has no appended data");
    const std::string_view from = app.raw ? app.blob : app.base64_blob;
    if (a.offset > from.size()) throw Error(fmt::format("offset {} is past the appended data's end (a truncated file?)", a.offset));
    BlockBytes b = app.raw ? BlockBytes::whole(from.substr(a.offset)) : BlockBytes::base64(from.substr(a.offset));
    return values_of(read_block(b, layout), a.type, layout.big_endian);
  }
  throw Error(fmt::format("format \"{}\" (VTK writes ascii, binary or appended)", a.format));
}

// Every piece's points and wanted arrays, joined in piece order; each array in every piece once,
// with one component count, and every value finite.
VtkPointArrays join_pieces(const Document& d, const Layout& layout, const Appended& app, const std::filesystem::path& path) {
  VtkPointArrays out;
  std::map<std::string, std::size_t> pieces_with;
  for (std::size_t k = 0; k < d.pieces.size(); ++k) {
    const Piece& piece = d.pieces[k];
    out.points += piece.points;
    bool has_points = false;
    for (const DataArray& a : piece.arrays) {
      std::vector<double> v;
      try {
        v = array_values(a, layout, app);
      } catch (const Error& e) {
        throw file_error(path, fmt::format("piece {}, {} array: {}", k + 1, a.name, e.what()));
      }
      if (a.points && a.components != 3)
        throw file_error(path, fmt::format("piece {}: the Points array has {} components, not 3", k + 1, a.components));
      if (v.size() != piece.points * static_cast<std::uint64_t>(a.components))
        throw file_error(path, fmt::format("piece {}: the {} array holds {} values for {} points of {} component{}", k + 1, a.name, v.size(),
                                           piece.points, a.components, a.components == 1 ? "" : "s"));
      for (double x : v)
        if (!std::isfinite(x)) throw file_error(path, fmt::format("piece {}: a non-finite number in the {} array", k + 1, a.name));
      if (a.points) {
        has_points = true;
        out.xyz.insert(out.xyz.end(), v.begin(), v.end());
        continue;
      }
      auto [slot, first] = out.components.emplace(a.name, a.components);
      if (!first && slot->second != a.components)
        throw file_error(path, fmt::format("the {} array has {} components in one piece and {} in another", a.name, slot->second, a.components));
      if (pieces_with[a.name]++ != k) throw file_error(path, fmt::format("piece {} has no {} array, or has it twice", k + 1, a.name));
      auto& joined = out.point_data[a.name];
      joined.insert(joined.end(), v.begin(), v.end());
    }
    if (!has_points && piece.points > 0)
      throw file_error(path, fmt::format("piece {} has {} points and no <Points> array", k + 1, piece.points));
  }
  for (const auto& [name, n] : pieces_with)
    if (n != d.pieces.size()) throw file_error(path, fmt::format("the {} array is in {} of the {} pieces", name, n, d.pieces.size()));
  return out;
}

}  // namespace

VtkPointArrays read_vtk_xml_points(const std::string& text, const std::set<std::string>& wanted, const std::filesystem::path& path) {
  const SplitFile file = split_appended(text, path);
  const Document d = parse_document(file.xml, wanted, path);
  const Layout layout = layout_of(d, path);
  Appended app;
  app.raw = d.encoding == "raw";
  app.blob = file.blob;
  app.base64_blob = app.raw ? file.blob : file.blob.substr(0, std::min(file.blob.find('<'), file.blob.size()));
  return join_pieces(d, layout, app, path);
}

}  // namespace clumpkit::dem
