// libFuzzer harness: the piling config reader of `clumpkit pile`, `study` and `repose` (TOML)
// over the study preset, as `--config` reads it. A clumpkit::Error is the reader refusing the
// file; anything else is a defect.
#include "fuzz_input.hpp"

#include "clumpkit/dem/piling.hpp"
#include "clumpkit/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = clumpkit::fuzz::write_input(data, size, "pile.toml");
  try {
    clumpkit::dem::load_piling_config(path);
  } catch (const clumpkit::Error&) {
  }
  return 0;
}
