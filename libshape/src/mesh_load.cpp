// Mesh input through assimp: every format it reads, triangulated, units converted to metres.
#include "clumpkit/atomic_file.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/mesh_io.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

namespace clumpkit::shape {
namespace {

// MemAvailable from /proc/meminfo in bytes; 0 when unknown.
std::uintmax_t available_memory() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::uintmax_t kb = 0;
  std::string unit;
  while (in >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024;
  return 0;
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

void check_file(const std::filesystem::path& path, const Assimp::Importer& importer) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw Error(fmt::format("cannot read '{}': no such file; check the path", path.string()));
  if (std::filesystem::is_directory(path, ec))
    throw Error(fmt::format("cannot read '{}': it is a directory, not a mesh file", path.string()));
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw Error(fmt::format("cannot read '{}': {}", path.string(), ec.message()));
  if (size == 0) throw Error(fmt::format("'{}' is empty (0 bytes): it holds no mesh; check that the export finished", path.string()));
  // Parsing needs several times the file size (text formats about 10x); refuse before trying.
  constexpr std::uintmax_t parse_factor = 10;
  const auto avail = available_memory();
  if (avail > 0 && size > avail / parse_factor)
    throw Error(fmt::format("'{}' is {:.1f} GB, too large to read in the {:.1f} GB of memory available "
                            "(reading needs about {}x the file size); decimate the mesh first",
                            path.string(), size / 1e9, avail / 1e9, parse_factor));
  const std::string ext = lower(path.extension().string());
  if (ext.empty())
    throw Error(fmt::format("'{}' has no file extension, so its format is unknown; rename it with the "
                            "extension of its format (.stl, .obj, .ply, .off, .gltf, .3mf, ...)", path.string()));
  if (!importer.IsExtensionSupported(ext)) {
    std::string list;
    importer.GetExtensionList(list);
    throw Error(fmt::format("unknown mesh format '{}' for '{}'; readable formats: {}", ext, path.string(), list));
  }
}

// One line of a PLY header: "ply" first, then format, comment, obj_info, element NAME COUNT,
// property TYPE NAME, property list TYPE TYPE NAME, end_header; printable ASCII only.
bool ply_header_line_ok(std::string line, int n) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
  for (const char c : line)
    if (c < 32 || c > 126) return false;
  std::stringstream ss(line);
  std::vector<std::string> w;
  for (std::string t; ss >> t;) w.push_back(t);
  if (n == 0) return w.size() == 1 && w[0] == "ply";
  if (w.empty()) return false;
  static const std::set<std::string> types = {"char", "uchar", "short", "ushort", "int", "uint", "float", "double",
                                              "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
  const auto count = [](const std::string& t) { return !t.empty() && t.find_first_not_of("0123456789") == std::string::npos; };
  if (w[0] == "comment" || w[0] == "obj_info") return true;
  if (w[0] == "end_header") return w.size() == 1;
  if (w[0] == "format")
    return w.size() == 3 && (w[1] == "ascii" || w[1] == "binary_little_endian" || w[1] == "binary_big_endian") &&
           w[2] == "1.0";
  if (w[0] == "element") return w.size() == 3 && count(w[2]);
  if (w[0] == "property")
    return (w.size() == 3 && types.count(w[1])) ||
           (w.size() == 5 && w[1] == "list" && types.count(w[2]) && types.count(w[3]));
  return false;
}

// The element counts a PLY or OFF header states, checked against the bytes the file has: assimp
// trusts them (a header claiming 1e8 vertices takes minutes, a short file crashes its
// triangulation). Each vertex needs at least 12 bytes in binary PLY (three floats) and 6 in text
// ("0 0 0\n"); each face 13 in binary (a count and three ints, or less with smaller types: 4)
// and 8 in text ("3 0 1 2\n").
void check_header_counts(const std::filesystem::path& path, std::uintmax_t size, const std::string& ext) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  double vertices = 0, faces = 0, need = 0;  // the header's counts, and the fewest bytes they take
  if (ext == ".ply") {
    bool binary = false, ended = false;
    for (int n = 0; n < 200 && std::getline(in, line); ++n) {
      std::stringstream ss(line);
      std::string word, kind;
      ss >> word;
      // The header's grammar is checked before assimp reads the file: found by fuzzing
      // (fuzz/corpus/mesh/ply-garbled-header.ply), a garbled header line corrupts assimp's heap.
      if (!ply_header_line_ok(line, n))
        throw Error(fmt::format("'{}': PLY header line {} ('{}') is not a PLY header line; the file is corrupt",
                                path.string(), n + 1, line.substr(0, 60)));
      if (word == "format") binary = line.find("binary") != std::string::npos;
      if (word == "element") {
        double count = 0;  // ply_header_line_ok has checked it is a whole number
        ss >> kind >> count;
        if (kind == "vertex") vertices = count;
        if (kind == "face") faces = count;
      }
      if (word == "end_header") {
        ended = true;
        break;
      }
    }
    // Found by fuzzing (fuzz/corpus/mesh/ply-no-end-header.ply): without its end_header line,
    // assimp's PLY reader reads on at the end of the file for ever.
    if (!ended)
      throw Error(fmt::format("'{}': the PLY header has no end_header line within its first 200 lines; the file is "
                              "corrupt or not a PLY file", path.string()));
    need = vertices * (binary ? 12 : 6) + faces * (binary ? 4 : 8);
  } else if (ext == ".off") {
    std::string word, tokens;  // OFF (or COFF, NOFF, ...), then the counts; '#' starts a comment
    for (int n = 0; n < 200 && std::getline(in, line); ++n) {
      if (const auto cut = line.find('#'); cut != std::string::npos) line.resize(cut);
      tokens.push_back(' ');
      tokens.append(line);
    }
    std::stringstream ss(tokens);
    vertices = faces = -1;
    ss >> word >> vertices >> faces;
    if (!ss || vertices < 0 || faces < 0)
      throw Error(fmt::format("'{}': the OFF header has no vertex and face counts after '{}'; the file is corrupt", path.string(), word));
    need = vertices * 6 + faces * 8;
  }
  if (need > static_cast<double>(size))
    throw Error(fmt::format("'{}' is corrupt or truncated: its header states {:.0f} vertices and {:.0f} faces (at least "
                            "{:.0f} bytes), but the file has {} bytes; re-export it",
                            path.string(), vertices, faces, need, size));
}

}  // namespace

Mesh load_mesh(const std::filesystem::path& path, LengthUnit unit, LoadReport* report) {
  Assimp::Importer importer;
  check_file(path, importer);
  check_header_counts(path, std::filesystem::file_size(path), lower(path.extension().string()));
  protect_input(path);
  importer.SetPropertyBool(AI_CONFIG_PP_PTV_NORMALIZE, false);
  // ValidateDataStructure runs first: it turns bad indices and short arrays of a broken file into
  // an error instead of a crash in the steps after it.
  const aiScene* scene = importer.ReadFile(path.string(), aiProcess_ValidateDataStructure);
  if (scene) {
    // A reader can flag a mesh as holding polygons it does not hold (a malformed ASCII PLY, found
    // by fuzzing: fuzz/corpus/mesh/assimp-ply-flags.ply, whose broken last face has no vertices);
    // Triangulate then aborts on an assertion.
    // The flags are set from the faces themselves before the other steps run.
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
      aiMesh* am = scene->mMeshes[m];
      unsigned types = 0;
      for (unsigned f = 0; f < am->mNumFaces; ++f) {
        const unsigned n = am->mFaces[f].mNumIndices;
        if (n == 0)
          throw Error(fmt::format("'{}': face {} has no vertices; the file is corrupt or truncated, re-export it",
                                  path.string(), f));
        types |= n == 1 ? aiPrimitiveType_POINT : n == 2 ? aiPrimitiveType_LINE : n == 3 ? aiPrimitiveType_TRIANGLE
                                                                                        : aiPrimitiveType_POLYGON;
      }
      am->mPrimitiveTypes = types;
    }
    scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_PreTransformVertices);
  }
  if (!scene && (std::string(importer.GetErrorString()).find("No output meshes") != std::string::npos ||
                 std::string(importer.GetErrorString()).find("contains no faces") != std::string::npos))
    throw Error(fmt::format("'{}' holds no triangle faces; a solid needs a closed surface of faces", path.string()));
  if (!scene)
    throw Error(fmt::format("cannot read '{}' as a mesh: {}; check that the file is a valid mesh of its format",
                            path.string(), importer.GetErrorString()));

  LoadReport local;
  LoadReport& rep = report ? *report : local;
  rep = LoadReport{};
  const double s = metres_per(unit);
  Mesh mesh;
  std::map<std::array<double, 3>, int> index_of;  // exact-position welding
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    std::vector<int> remap(am->mNumVertices);
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw Error(fmt::format("'{}': vertex {} has a non-finite coordinate ({}, {}, {}); the file is corrupt, "
                                "re-export it", path.string(), v, p.x, p.y, p.z));
      const std::array<double, 3> key{p.x * s, p.y * s, p.z * s};
      auto [it, inserted] = index_of.try_emplace(key, static_cast<int>(mesh.vertices.size()));
      if (inserted) mesh.vertices.emplace_back(key[0], key[1], key[2]);
      else ++rep.merged_vertices;
      remap[v] = it->second;
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) {
        ++rep.dropped_primitives;
        continue;
      }
      for (unsigned k = 0; k < 3; ++k)
        if (face.mIndices[k] >= am->mNumVertices)
          throw Error(fmt::format("'{}': face {} refers to vertex {}, but the mesh has {} vertices; the file is "
                                  "corrupt, re-export it", path.string(), f, face.mIndices[k], am->mNumVertices));
      mesh.faces.push_back({remap[face.mIndices[0]], remap[face.mIndices[1]], remap[face.mIndices[2]]});
    }
  }
  rep.input_faces = mesh.faces.size();
  if (rep.dropped_primitives > 0)
    rep.warnings.push_back(fmt::format("ignored {} point or line primitives", rep.dropped_primitives));
  if (mesh.faces.empty())
    throw Error(fmt::format("'{}' holds no triangle faces ({} vertices, {} meshes); a solid needs a closed "
                            "surface of faces", path.string(), mesh.vertices.size(), scene->mNumMeshes));
  // Drop vertices no face uses, so the mesh is exactly its faces.
  std::vector<int> used(mesh.vertices.size(), -1);
  Mesh compact;
  for (auto& f : mesh.faces)
    for (int& i : f) {
      if (used[i] < 0) {
        used[i] = static_cast<int>(compact.vertices.size());
        compact.vertices.push_back(mesh.vertices[i]);
      }
      i = used[i];
    }
  compact.faces = std::move(mesh.faces);
  return compact;
}

}  // namespace clumpkit::shape
