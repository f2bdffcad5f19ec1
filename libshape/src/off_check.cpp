// The checks an OFF file passes before assimp reads it. assimp trusts the header's counts (a
// count it misreads is allocated: "OFF666...6" asked for 34 GB) and reads a face's index past
// the vertices as a valid corner. Found by fuzzing: fuzz/corpus/mesh/off-*.off.
#include "clumpkit/error.hpp"
#include "ply_check.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace clumpkit::shape {
namespace {

// The line without its comment ('#' to the line's end).
void cut_comment(std::string& line) {
  if (const auto cut = line.find('#'); cut != std::string::npos) line.resize(cut);
}

// One word of the file with the line it is on (1-based).
struct Word {
  std::string text;
  std::size_t line = 0;
};

// The header as assimp's OFF reader takes it: an optional keyword [ST][C][N][4][n]OFF, which may
// be glued to the first count ("OFF8 6 0"); after an 'n' the vertex dimension; then the vertex,
// face and edge counts. `data_line`: the line the vertices start on.
struct OffHeader {
  double vertices = -1, faces = -1;
  std::size_t data_line = 0;
};

// The keyword's length at the start of `word` and whether it states a dimension ('n'); assimp
// strips the prefix letters even when OFF does not follow (a header-less file).
std::size_t keyword_length(const std::string& word, bool& dimension) {
  std::size_t at = word.compare(0, 2, "ST") == 0 ? 2 : 0;
  for (const char letter : {'C', 'N', '4', 'n'})
    if (at < word.size() && word[at] == letter) {
      dimension = letter == 'n';
      ++at;
    }
  return word.compare(at, 3, "OFF") == 0 ? at + 3 : at;
}

// A count as a whole number (assimp reads its digits as an unsigned int and wraps past 2^32: a
// count it would wrap is refused by the size check, as it needs more bytes than any file has).
double whole_count(const std::filesystem::path& path, const Word& w, const char* what) {
  const bool digits = !w.text.empty() && w.text.find_first_not_of("0123456789") == std::string::npos;
  if (!digits)
    throw Error(fmt::format("'{}' line {}: the OFF header's {} is '{}', not a whole number; the file is corrupt",
                            path.string(), w.line, what, w.text));
  return std::stod(w.text);
}

OffHeader read_off_header(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<Word> words;  // after the keyword: the dimension if stated, then the three counts
  std::string keyword;
  bool keyword_seen = false, dimension = false;
  std::size_t line_no = 0;
  for (std::string line; words.size() < 4 && line_no < 200 && std::getline(in, line);) {
    ++line_no;
    cut_comment(line);
    std::stringstream ss(line);
    for (std::string w; words.size() < 4 && ss >> w;) {
      if (!keyword_seen) {
        keyword_seen = true;
        const std::size_t k = keyword_length(w, dimension);
        keyword = w.substr(0, k);
        if (k == w.size()) continue;
        w.erase(0, k);  // a count glued to the keyword
      }
      words.push_back({w, line_no});
    }
  }
  if (!keyword_seen) throw Error(fmt::format("'{}': the file is empty or only comments; it holds no OFF mesh", path.string()));
  const std::size_t first = dimension ? 1 : 0;  // the dimension after 'n': assimp reads up to 3
  if (dimension && !words.empty() && whole_count(path, words[0], "vertex dimension") > 3)
    throw Error(fmt::format("'{}' line {}: the OFF header states vertices of dimension {}; a mesh's vertices have 3 coordinates",
                            path.string(), words[0].line, words[0].text));
  if (words.size() < first + 2)
    throw Error(fmt::format("'{}': the OFF header has no vertex and face counts after '{}'; the file is corrupt", path.string(),
                            words.empty() ? keyword : words.back().text));
  OffHeader h;
  h.vertices = whole_count(path, words[first], "vertex count");
  h.faces = whole_count(path, words[first + 1], "face count");
  h.data_line = words[first + 1].line + 1;  // the edge count, if any, shares the face count's line
  return h;
}

// Every face names vertices the file has. One vertex a line, then one face a line ("k i1 ... ik
// [colour]"), as assimp reads them.
void check_off_faces(const std::filesystem::path& path, const OffHeader& h) {
  const auto vertices = static_cast<std::size_t>(h.vertices), faces = static_cast<std::size_t>(h.faces);
  std::ifstream in(path, std::ios::binary);
  std::size_t seen = 0, line_no = 0;  // data lines after the header
  for (std::string line; std::getline(in, line);) {
    if (++line_no < h.data_line) continue;
    cut_comment(line);
    std::stringstream ss(line);
    std::string first;
    if (!(ss >> first)) continue;
    if (seen++ < vertices) continue;
    if (seen > vertices + faces) break;
    const std::size_t face = seen - vertices;
    double k = 0;
    std::stringstream fs(line);
    fs >> k;
    if (!(k >= 1 && k <= 1e6 && k == std::floor(k)))
      throw Error(fmt::format("'{}' line {}: face {} has {} corners; the file is corrupt", path.string(), line_no, face, first));
    for (int c = 0; c < static_cast<int>(k); ++c) {
      double index = -1;
      if (!(fs >> index))
        throw Error(fmt::format("'{}' line {}: face {} lists {} of its {} vertices; the file is corrupt", path.string(), line_no, face, c, k));
      if (!(index >= 0 && index < static_cast<double>(vertices) && index == std::floor(index)))
        throw Error(fmt::format("'{}' line {}: face {} names vertex {:g} and the file has vertices 0 to {}; the file is corrupt",
                                path.string(), line_no, face, index, vertices == 0 ? 0 : vertices - 1));
    }
  }
}

}  // namespace

// Each vertex needs at least 6 bytes ("0 0 0\n"), each face 8 ("3 0 1 2\n"); a short file
// crashes assimp's triangulation.
void check_off(const std::filesystem::path& path, std::uintmax_t size) {
  const OffHeader h = read_off_header(path);
  check_stated_counts(path, h.vertices, h.faces, h.vertices * 6 + h.faces * 8, size);
  check_off_faces(path, h);
}

}  // namespace clumpkit::shape
