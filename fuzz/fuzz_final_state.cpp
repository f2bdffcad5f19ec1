// libFuzzer harness: the final-state reader of `clumpkit repose` (a VTK XML file in any data
// mode, its XML parsed by expat and its blocks base64- and zlib-decoded, or a LIGGGHTS/LAMMPS
// text dump), and the read-out of what it read in the study preset's box.
// A clumpkit::Error is the reader refusing the file; anything else is a defect.
#include "fuzz_input.hpp"

#include "clumpkit/dem/piling/piling.hpp"
#include "clumpkit/dem/piling/piling_readout.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return clumpkit::fuzz::read_as_file(data, size, "final.dump", [](const auto& path) {
    const auto state = clumpkit::dem::read_final_state(path);
    const clumpkit::dem::PilingConfig config;
    clumpkit::dem::ReposeResult result;
    clumpkit::dem::read_out(config, state, clumpkit::dem::state_equivalent_diameter(state), result);
  });
}
