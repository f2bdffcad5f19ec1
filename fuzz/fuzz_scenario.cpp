// libFuzzer harness: the scenario reader of `clumpkit run` (TOML). A clumpkit::Error is the
// reader refusing the file; anything else is a defect.
#include "fuzz_input.hpp"

#include "clumpkit/dem/scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return clumpkit::fuzz::read_as_file(data, size, "scenario.toml",
                                      [](const auto& path) { clumpkit::dem::load_scenario(path); });
}
