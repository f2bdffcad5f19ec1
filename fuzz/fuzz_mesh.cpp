// libFuzzer harness: the mesh loader (`load_mesh`: our PLY/OFF header checks, then assimp with
// its structure validation, then our index and coordinate checks). The first byte picks the
// extension (binary or ASCII STL, PLY, OFF, OBJ), the rest is the file. A clumpkit::Error is the
// loader refusing the file; anything else (or a crash inside assimp) is a defect.
#include "fuzz_input.hpp"

#include "clumpkit/shape/mesh_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const char* extensions[] = {"stl", "ply", "off", "obj"};
  return clumpkit::fuzz::read_as_file(data + 1, size - 1, std::string("mesh.") + extensions[data[0] % 4],
                                      [](const auto& path) { clumpkit::shape::load_mesh(path); });
}
