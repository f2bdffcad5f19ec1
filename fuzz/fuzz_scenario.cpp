// libFuzzer harness: the scenario reader of `clumpkit run` (TOML). A clumpkit::Error is the
// reader refusing the file; anything else is a defect.
#include "fuzz_input.hpp"

#include "clumpkit/dem/scenario.hpp"
#include "clumpkit/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = clumpkit::fuzz::write_input(data, size, "scenario.toml");
  try {
    clumpkit::dem::load_scenario(path);
  } catch (const clumpkit::Error&) {
  }
  return 0;
}
