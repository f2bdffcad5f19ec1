// libFuzzer harness: the piling config reader of `clumpkit pile`, `study` and `repose` (TOML)
// over the study preset, as `--config` reads it. A clumpkit::Error is the reader refusing the
// file; anything else is a defect.
#include "fuzz_input.hpp"

#include "clumpkit/dem/piling/piling.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return clumpkit::fuzz::read_as_file(data, size, "pile.toml",
                                      [](const auto& path) { clumpkit::dem::load_piling_config(path); });
}
