// Mesh input through assimp: every format it reads, triangulated, units converted to metres.
#include "clumpkit/atomic_file.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/input_file.hpp"
#include "clumpkit/shape/mesh_io.hpp"
#include "ply_check.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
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
  check_input_path(path, "mesh file");
  std::error_code ec;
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

// A binary STL states its triangle count in bytes 80-83 and needs 84 + 50 n bytes; assimp answers
// a count the file cannot hold with "Failed to determine STL storage representation". An ASCII
// STL ("solid" with "facet" in its first kilobyte) is left to assimp.
void check_stl_size(const std::filesystem::path& path, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  std::string head(1024, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (head.rfind("solid", 0) == 0 && head.find("facet") != std::string::npos) return;
  if (size < 84)
    throw Error(fmt::format("'{}' is {} bytes: too short for a binary STL (an 80-byte header and a triangle count) and "
                            "not an ASCII one; the file is cut or not an STL", path.string(), size));
  std::uint32_t triangles = 0;
  std::memcpy(&triangles, head.data() + 80, sizeof triangles);
  const std::uintmax_t needed = 84 + 50 * static_cast<std::uintmax_t>(triangles);
  if (needed > size)
    throw Error(fmt::format("'{}': its binary STL header states {} triangles, which need {} bytes, and the file has {}; "
                            "it is cut short or not an STL (export it again)", path.string(), triangles, needed, size));
}

// The scene assimp reads, validated first (ValidateDataStructure turns bad indices and short
// arrays of a broken file into an error instead of a crash in the steps after it), triangulated
// and flattened. A reader can flag a mesh as holding polygons it does not hold (a malformed ASCII
// PLY, found by fuzzing: fuzz/corpus/mesh/assimp-ply-flags.ply, whose broken last face has no
// vertices); Triangulate then aborts on an assertion, so the flags are set from the faces
// themselves before the other steps run.
const aiScene* read_scene(Assimp::Importer& importer, const std::filesystem::path& path) {
  importer.SetPropertyBool(AI_CONFIG_PP_PTV_NORMALIZE, false);
  const aiScene* scene = importer.ReadFile(path.string(), aiProcess_ValidateDataStructure);
  if (scene) {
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
  return scene;
}

// Every mesh of the scene as one: vertices in metres welded at exactly equal positions, the
// triangles kept, points and lines counted in `rep` and dropped.
Mesh welded_triangles(const aiScene* scene, double metres, const std::filesystem::path& path, LoadReport& rep) {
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
      const std::array<double, 3> key{p.x * metres, p.y * metres, p.z * metres};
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
  return mesh;
}

// The mesh without the vertices no face uses, so that it is exactly its faces.
Mesh without_unused_vertices(Mesh mesh) {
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

}  // namespace

Mesh load_mesh(const std::filesystem::path& path, LengthUnit unit, LoadReport* report) {
  Assimp::Importer importer;
  check_file(path, importer);
  const std::string ext = lower(path.extension().string());
  if (ext == ".ply") check_ply(path, std::filesystem::file_size(path));
  if (ext == ".off") check_off(path, std::filesystem::file_size(path));
  if (ext == ".stl") check_stl_size(path, std::filesystem::file_size(path));
  protect_input(path);
  const aiScene* scene = read_scene(importer, path);
  LoadReport local;
  LoadReport& rep = report ? *report : local;
  rep = LoadReport{};
  Mesh mesh = welded_triangles(scene, metres_per(unit), path, rep);
  rep.input_faces = mesh.faces.size();
  if (rep.dropped_primitives > 0)
    rep.warnings.push_back(fmt::format("ignored {} point or line primitives", rep.dropped_primitives));
  if (mesh.faces.empty())
    throw Error(fmt::format("'{}' holds no triangle faces ({} vertices, {} meshes); a solid needs a closed "
                            "surface of faces", path.string(), mesh.vertices.size(), scene->mNumMeshes));
  Mesh compact = without_unused_vertices(std::move(mesh));
  if (auto w = implausible_size_warning(compact, unit); !w.empty()) rep.warnings.push_back(std::move(w));
  return compact;
}

std::string implausible_size_warning(const Mesh& mesh, LengthUnit unit) {
  if (mesh.vertices.empty()) return "";
  Eigen::Vector3d lo = mesh.vertices.front(), hi = lo;
  for (const auto& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const double extent = (hi - lo).maxCoeff();  // m
  constexpr double smallest = 5e-5, largest = 0.5;  // a particle: a fine powder grain to a boulder
  if (extent >= smallest && extent <= largest) return "";
  // The unit that puts the extent nearest a seed's 3 mm.
  const double file_value = extent / metres_per(unit);
  LengthUnit best = unit;
  double best_gap = INFINITY;
  for (const LengthUnit u : {LengthUnit::mm, LengthUnit::cm, LengthUnit::m, LengthUnit::in}) {
    const double gap = std::abs(std::log(file_value * metres_per(u) / 3e-3));
    if (gap < best_gap) best = u, best_gap = gap;
  }
  const std::string size = extent < 1e-3 ? fmt::format("{:.3g} µm", extent * 1e6) : fmt::format("{:.3g} m", extent);
  return fmt::format("the mesh is {} across read as {}, implausible for a particle{}", size, to_string(unit),
                     best != unit ? fmt::format("; if its coordinates are in {}, give --units {}", to_string(best), to_string(best))
                                  : std::string("; check --units"));
}

}  // namespace clumpkit::shape
