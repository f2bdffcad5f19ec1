// libFuzzer harness: the sphere-list importers of `clumpkit import` (LIGGGHTS, LAMMPS molecule
// with its mass header, Yade, CSV). The first byte picks the format, the rest is the file.
// A clumpkit::Error is the importer refusing the file; anything else is a defect.
#include "fuzz_input.hpp"

#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using clumpkit::shape::ImportFormat;
  if (size == 0) return 0;
  constexpr ImportFormat formats[] = {ImportFormat::liggghts, ImportFormat::lammps, ImportFormat::yade,
                                      ImportFormat::csv};
  const ImportFormat format = formats[data[0] % 4];
  const auto path = clumpkit::fuzz::write_input(data + 1, size - 1, "spheres.txt");
  try {
    clumpkit::shape::import_spheres(path, format, clumpkit::shape::LengthUnit::mm);
    if (format == ImportFormat::lammps) clumpkit::shape::lammps_molecule_mass(path, clumpkit::shape::LengthUnit::cm);
  } catch (const clumpkit::Error&) {
  }
  return 0;
}
