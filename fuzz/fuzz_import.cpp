// libFuzzer harness: the sphere-list importers of `clumpkit import` (LIGGGHTS, LAMMPS molecule
// with its mass header, Yade, CSV). The first byte picks the format, the rest is the file.
// A clumpkit::Error is the importer refusing the file; anything else is a defect.
#include "fuzz_input.hpp"

#include "clumpkit/shape/clump_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using clumpkit::shape::ImportFormat;
  using clumpkit::shape::LengthUnit;
  if (size == 0) return 0;
  constexpr ImportFormat formats[] = {ImportFormat::liggghts, ImportFormat::lammps, ImportFormat::yade,
                                      ImportFormat::csv};
  const ImportFormat format = formats[data[0] % 4];
  return clumpkit::fuzz::read_as_file(data + 1, size - 1, "spheres.txt", [format](const auto& path) {
    clumpkit::shape::import_spheres(path, format, LengthUnit::mm);
    if (format == ImportFormat::lammps) clumpkit::shape::lammps_molecule_mass(path, LengthUnit::cm);
  });
}
