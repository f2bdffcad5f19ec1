// libFuzzer harness: the clump-file reader (`read_clump_file`, what info, export, pile and run
// read). A clumpkit::Error is the reader refusing the file; anything else is a defect.
#include "fuzz_input.hpp"

#include "clumpkit/shape/clump_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return clumpkit::fuzz::read_as_file(data, size, "clump.json",
                                      [](const auto& path) { clumpkit::shape::read_clump_file(path); });
}
