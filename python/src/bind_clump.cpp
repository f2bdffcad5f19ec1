// Clumps: the fit (one count, a list, or the smallest count reaching a precision), the clump
// document with its mass properties and metrics, its file, its exports and its preview; the
// exact union of any sphere set.
#include "bindings.hpp"
#include "call_guard.hpp"

#include "clumpkit/atomic_file.hpp"
#include "clumpkit/bounds.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump_document.hpp"
#include "clumpkit/shape/clump_export.hpp"
#include "clumpkit/shape/clump_file.hpp"
#include "clumpkit/shape/clump_metrics.hpp"
#include "clumpkit/shape/fit_auto.hpp"
#include "clumpkit/shape/fit_clump.hpp"
#include "clumpkit/shape/mesh_health.hpp"
#include "clumpkit/shape/preview_svg.hpp"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <fmt/format.h>

#include <optional>

namespace clumpkit::python {
namespace {

using shape::ClumpDocument;

py::dict metrics_dict(const shape::ClumpMetrics& m) {
  py::dict d;
  d["precision"] = m.precision;
  d["dice"] = m.dice;
  d["iou"] = m.iou;
  d["volume_ratio"] = m.volume_ratio;
  d["inside_fraction"] = m.inside_fraction;
  d["coverage"] = m.coverage;
  d["inertia_ratio"] = Eigen::Vector3d(m.inertia_ratio);
  d["inertia_ratio_mass_matched"] = Eigen::Vector3d(m.inertia_ratio_mass_matched);
  d["com_offset"] = m.com_offset;
  d["surface_deviation_rms"] = m.surface_deviation_rms;
  d["surface_deviation_max"] = m.surface_deviation_max;
  d["max_protrusion"] = m.max_protrusion;
  d["sphere_groups"] = m.sphere_groups;
  d["area_ratio"] = m.area_ratio;
  d["min_radius"] = m.min_radius;
  return d;
}

py::dict union_dict(const shape::UnionProperties& u, double density) {
  py::dict d;
  d["volume"] = u.volume;
  d["mass"] = density * u.volume;
  d["area"] = u.area;
  d["centre_of_mass"] = Eigen::Vector3d(u.centroid);
  d["inertia"] = Eigen::Matrix3d(density * u.inertia);
  d["relative_error"] = u.relative_error;
  return d;
}

struct FitArgs {
  std::vector<int> counts;  // empty: the smallest count reaching `target`
  double target = shape::default_target_precision;
  int max_spheres = 100;
  std::optional<double> mass, density;
  std::string units = "mm";
};

std::vector<ClumpDocument> fit(const shape::Mesh& mesh, const FitArgs& a, shape::FitOptions options,
                               const shape::TimeStepMaterial& material, py::object progress) {
  const InputScope inputs;
  CallGuard guard(std::move(progress));
  options.progress = [&guard](const shape::FitProgress& p) {
    guard.report(p.spheres, p.start, p.stage, p.stages, p.evaluations, p.objective, p.precision_estimate);
  };
  options.stop = [&guard] { return guard.stopped(); };
  const shape::MassSpec spec{a.mass, a.density};
  const shape::LengthUnit unit = shape::parse_length_unit(a.units);
  std::vector<ClumpDocument> docs;
  try {
    py::gil_scoped_release release;
    shape::Mesh closed = mesh;
    std::string warning;
    shape::require_closed_solid(closed, "the mesh", &warning);
    const shape::ClumpFitter fitter(closed, options);
    if (a.counts.empty()) {
      shape::AutoFitOptions ao;
      ao.max_spheres = a.max_spheres;
      const shape::AutoFit search = shape::fit_to_precision(fitter, a.target, ao);
      ClumpDocument doc = shape::fitted_clump_document(closed, search.fit, options, spec, material, unit, "auto");
      doc.fit->target_precision = search.target, doc.fit->target_reached = search.reached;
      if (!search.reached)
        doc.notes.push_back(fmt::format("precision {} not reached: {}; the best fit found, N = {} (precision {:.4f})", a.target,
                                        search.stopped, search.spheres, search.precision));
      docs.push_back(std::move(doc));
    } else {
      for (int n : a.counts) docs.push_back(shape::fitted_clump_document(closed, fitter.fit(n), options, spec, material, unit, std::to_string(n)));
    }
    if (!warning.empty())
      for (auto& d : docs) d.notes.insert(d.notes.begin(), warning);
  } catch (const Stopped&) {
    guard.raise_if_stopped();
    throw;
  }
  guard.raise_if_stopped();  // a callable that raised after the last poll
  return docs;
}

}  // namespace

void bind_clump(py::module_& m) {
  py::class_<ClumpDocument>(m, "_Clump")
      .def("spheres", [](const ClumpDocument& d) { return sphere_rows(d.clump.spheres); })
      .def("mass", [](const ClumpDocument& d) { return d.clump.mass(); })
      .def("volume", [](const ClumpDocument& d) { return d.clump.union_unit.volume; })
      .def("inertia", [](const ClumpDocument& d) { return Eigen::Matrix3d(d.clump.inertia()); })
      .def("principal_moments", [](const ClumpDocument& d) { return Eigen::Vector3d(d.clump.density * d.clump.principal_moments); })
      .def("effective_density", [](const ClumpDocument& d) { return d.clump.density; })
      .def("particle_mass", [](const ClumpDocument& d) { return d.particle_mass; })
      .def("rotation", [](const ClumpDocument& d) { return Eigen::Matrix3d(d.clump.rotation); })
      .def("translation", [](const ClumpDocument& d) { return Eigen::Vector3d(d.clump.translation); })
      .def("relative_error", [](const ClumpDocument& d) { return d.clump.union_unit.relative_error; })
      .def("metrics", [](const ClumpDocument& d) -> py::object {
        if (!d.metrics) return py::none();
        return metrics_dict(*d.metrics);
      })
      .def("time_step",
           [](const ClumpDocument& d) {
             return shape::rayleigh_time_step(d.clump.min_radius(), d.clump.density, d.material.shear_modulus, d.material.poisson_ratio);
           })
      .def("notes", [](const ClumpDocument& d) { return d.notes; })
      .def("text", [](const ClumpDocument& d) { return shape::clump_file_text(d); })
      .def("save", [](const ClumpDocument& d, const std::string& path) { shape::write_clump_file(path, d); })
      .def_static("load",
                  [](const std::string& path) {
                    const InputScope inputs;
                    return shape::read_clump_file(path);
                  })
      .def(
          "export",
          [](const ClumpDocument& d, const std::string& target, const std::string& directory, double scale, std::optional<double> density,
             const std::string& name) {
            shape::ExportOptions o;
            o.scale = scale, o.density = density, o.name = name;
            std::vector<std::string> paths, warnings;
            const auto targets = target == "all" ? shape::all_export_targets() : std::vector{shape::parse_export_target(target)};
            for (const auto t : targets) {
              const shape::ExportResult r = shape::export_clump(d, t, o);
              for (const auto& p : shape::write_export(r, directory)) paths.push_back(p.string());
              warnings.insert(warnings.end(), r.warnings.begin(), r.warnings.end());
            }
            return py::make_tuple(paths, warnings);
          },
          py::arg("target"), py::arg("directory"), py::arg("scale"), py::arg("density"), py::arg("name"))
      .def(
          "export_files",
          [](const ClumpDocument& d, const std::string& target, const std::string& name) {
            shape::ExportOptions o;
            o.name = name;
            std::vector<std::pair<std::string, std::string>> files;
            for (const auto& f : shape::export_clump(d, shape::parse_export_target(target), o).files) files.emplace_back(f.name, f.contents);
            return files;
          },
          py::arg("target"), py::arg("name"))
      .def(
          "preview",
          [](const ClumpDocument& d, const shape::Mesh* mesh, const std::string& path, const std::string& title) {
            write_file_atomically(path, shape::clump_preview_svg(d.clump, mesh, title));
          },
          py::arg("mesh").none(true), py::arg("path"), py::arg("title"));

  m.def(
      "_fit",
      [](const shape::Mesh& mesh, const std::vector<int>& counts, double target, int max_spheres, std::optional<double> mass,
         std::optional<double> density, const std::string& units, double min_radius, double tolerance, const std::string& containment,
         double waviness, double inertia, std::uint64_t seed, int volume_samples, int surface_samples, int threads, bool allow_components,
         double shear_modulus, double poisson, double radius, bool no_overlap, py::object progress) {
        if (containment != "inside" && containment != "free")
          throw Error(fmt::format("containment '{}' is unknown; use 'inside' or 'free'", containment));
        checked(threads, thread_count_bound, "threads");
        FitArgs a{counts, target, max_spheres, mass, density, units};
        shape::FitOptions o;
        o.min_radius = min_radius, o.containment_tolerance = tolerance;
        o.containment = containment == "free" ? shape::Containment::free : shape::Containment::inside;
        o.waviness_weight = waviness, o.inertia_weight = inertia, o.seed = seed;
        o.volume_samples = volume_samples, o.surface_samples = surface_samples, o.threads = threads;
        o.allow_components = allow_components;
        o.radius = radius, o.no_overlap = no_overlap;
        return fit(mesh, a, o, {shear_modulus, poisson}, std::move(progress));
      },
      py::arg("mesh"), py::arg("counts"), py::arg("target"), py::arg("max_spheres"), py::arg("mass"), py::arg("density"),
      py::arg("units"), py::arg("min_radius"), py::arg("tolerance"), py::arg("containment"), py::arg("waviness"), py::arg("inertia"),
      py::arg("seed"), py::arg("volume_samples"), py::arg("surface_samples"), py::arg("threads"), py::arg("allow_components"),
      py::arg("shear_modulus"), py::arg("poisson"), py::arg("radius"), py::arg("no_overlap"), py::arg("progress"));

  m.def(
      "_union_properties",
      [](const py::handle& spheres, double density) {
        const auto s = spheres_of(spheres, "spheres");
        if (s.empty()) throw Error("spheres is empty; give at least one sphere (x, y, z, r)");
        shape::UnionProperties u;
        {
          py::gil_scoped_release release;
          u = shape::union_properties(s);
        }
        return union_dict(u, density);
      },
      py::arg("spheres"), py::arg("density"));
  m.def(
      "_clump_from_spheres",
      [](const py::handle& spheres, double density) {
        ClumpDocument d;
        d.clump = shape::canonical_clump(spheres_of(spheres, "spheres"));
        d.clump.density = density;
        shape::add_layout_notes(d);
        return d;
      },
      py::arg("spheres"), py::arg("density"));
  m.def("_export_targets", [] {
    std::vector<std::string> names;
    for (const auto t : shape::all_export_targets()) names.push_back(shape::to_string(t));
    return names;
  });
}

}  // namespace clumpkit::python
