// libFuzzer harness: the clump-file reader (`read_clump_file`, what info, export, pile and run
// read). A clumpkit::Error is the reader refusing the file; anything else is a defect.
#include "fuzz_input.hpp"

#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = clumpkit::fuzz::write_input(data, size, "clump.json");
  try {
    clumpkit::shape::read_clump_file(path);
  } catch (const clumpkit::Error&) {
  }
  return 0;
}
