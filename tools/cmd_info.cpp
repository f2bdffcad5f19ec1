// clumpkit info CLUMP.json [--against MESH] [--json]
#include "cli.hpp"
#include "clumpkit/shape/clump_document.hpp"
#include "clumpkit/shape/clump_file.hpp"
#include "clumpkit/shape/mesh_health.hpp"
#include "clumpkit/shape/mesh_io.hpp"
#include "clumpkit/shape/mesh_properties.hpp"
#include "report.hpp"

#include <fmt/format.h>

#include <iostream>
#include <memory>

namespace clumpkit::cli {
namespace {

using namespace clumpkit::shape;

struct InfoArgs {
  std::string clump, against, units = "mm";
  bool json = false;
};

void run_info(const InfoArgs& a) {
  ClumpDocument doc = read_clump_file(a.clump);
  const LengthUnit unit = parse_length_unit(a.units);
  if (!a.against.empty()) {
    Mesh mesh = load_mesh_warned(a.against, a.units);
    std::string warning;
    require_closed_solid(mesh, fmt::format("'{}'", a.against), &warning);
    if (!warning.empty()) warn(warning);
    set_metrics(doc, clump_metrics(doc.clump, mesh));
  }
  if (a.json) {
    std::cout << clump_file_text(doc);
    return;
  }
  fmt::print("{}{}\n", a.clump, a.against.empty() ? "" : fmt::format("  (metrics against {})", a.against));
  print_clump_summary(doc, unit);
}

}  // namespace

void add_info_command(CLI::App& app, Status&) {
  auto a = std::make_shared<InfoArgs>();
  CLI::App* cmd = app.add_subcommand("info", "show a clump file; with --against, its metrics against a mesh");
  cmd->add_option("CLUMP", a->clump, "clump file (JSON)")->required();
  cmd->add_option("--against", a->against, "closed mesh to recompute the metrics against (its own frame)");
  add_units_option(*cmd, a->units);
  cmd->add_flag("--json", a->json, "print the clump document as JSON (SI units)");
  cmd->callback([a] { run_info(*a); });
}

}  // namespace clumpkit::cli
