// clumpkit import FILE --from liggghts|lammps|yade|csv -o CLUMP.json
#include "cli.hpp"
#include "clumpkit/bounds.hpp"
#include "clumpkit/shape/clump_document.hpp"
#include "clumpkit/shape/clump_import.hpp"
#include "report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <memory>

namespace clumpkit::cli {
namespace {

using namespace clumpkit::shape;

struct ImportArgs {
  std::string file, from, output, units = "m";
  double density = 0;
};

void run_import(const ImportArgs& a) {
  if (a.density != 0) checked(a.density, density_bound, "--density");  // 0: not given
  const LengthUnit unit = parse_length_unit(a.units);
  const ImportFormat format = parse_import_format(a.from);
  const ImportedSpheres read = import_spheres(a.file, format, unit);
  ClumpDocument doc;
  doc.clump = canonical_clump(read.spheres);
  doc.notes = read.notes;
  add_layout_notes(doc);
  const StatedMass stated = format == ImportFormat::lammps ? lammps_molecule_mass(a.file, unit) : StatedMass{};
  if (a.density > 0) {
    doc.clump.density = a.density;
    if (stated.kg && std::abs(doc.clump.mass() / *stated.kg - 1) > 1e-9)
      doc.notes.push_back(fmt::format("--density {} kg/m^3 gives {:.6g} kg; the molecule file's header says {:.6g} kg",
                                      a.density, doc.clump.mass(), *stated.kg));
  } else if (stated.kg) {
    doc.clump.density = *stated.kg / doc.clump.union_unit.volume;
    doc.notes.push_back(fmt::format("{}: density {:.6g} kg/m^3 on the union volume", stated.note, doc.clump.density));
  } else {
    doc.clump.density = 1000.0;
    doc.notes.push_back(format == ImportFormat::lammps ? stated.note + "; no --density given: 1000 kg/m^3 assumed"
                                                       : "no --density given: 1000 kg/m^3 assumed on the union volume");
  }
  doc.source_mesh.imported_from = a.file;
  doc.source_mesh.format = a.from;
  doc.source_mesh.file_units = a.units;
  write_clump_file(a.output, doc);
  print_clump_summary(doc, LengthUnit::mm);
  fmt::print("wrote {} (union properties computed; metrics: clumpkit info {} --against MESH)\n", a.output, a.output);
}

}  // namespace

void add_import_command(CLI::App& app, Status&) {
  auto a = std::make_shared<ImportArgs>();
  CLI::App* cmd = app.add_subcommand("import", "read another tool's clump and compute its true union properties");
  cmd->add_option("FILE", a->file, "sphere list: LIGGGHTS spheres file, LAMMPS molecule, Yade textClumps, CSV")
      ->required();
  cmd->add_option("--from", a->from, "liggghts, lammps, yade or csv")->required();
  cmd->add_option("-o,--output", a->output, "clump file to write")->required();
  cmd->add_option("--units", a->units, "length unit of the file (default m)")
      ->check(CLI::IsMember({"mm", "cm", "m", "in"}))
      ->default_val("m");
  cmd->add_option("--density", a->density, "density on the union volume, kg/m^3 (default: a LAMMPS molecule file's mass header, else 1000)");
  cmd->callback([a] { run_import(*a); });
}

}  // namespace clumpkit::cli
