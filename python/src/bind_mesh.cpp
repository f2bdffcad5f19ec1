// Meshes: loaded by assimp or made from arrays; their properties, health, repair and split.
#include "bindings.hpp"

#include "clumpkit/atomic_file.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/mesh_health.hpp"
#include "clumpkit/shape/mesh_io.hpp"
#include "clumpkit/shape/mesh_properties.hpp"
#include "clumpkit/shape/mesh_repair.hpp"
#include "clumpkit/shape/mesh_split.hpp"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <fmt/format.h>

namespace clumpkit::python {
namespace {

using shape::Mesh;

py::dict properties_dict(const shape::MeshProperties& p) {
  py::dict d;
  d["volume"] = p.volume;
  d["area"] = p.area;
  d["centroid"] = Eigen::Vector3d(p.centroid);
  d["inertia"] = Eigen::Matrix3d(p.inertia);
  d["principal_moments"] = Eigen::Vector3d(p.principal.moments);
  d["principal_axes"] = Eigen::Matrix3d(p.principal.axes);
  d["dimensions"] = py::make_tuple(p.dimensions.length, p.dimensions.width, p.dimensions.thickness);
  d["equivalent_diameter"] = p.equivalent_diameter;
  d["sphericity"] = p.sphericity;
  return d;
}

py::dict health_dict(const shape::MeshHealth& h) {
  py::dict d;
  d["vertices"] = h.vertices;
  d["faces"] = h.faces;
  d["degenerate_faces"] = h.degenerate_faces;
  d["border_edges"] = h.border_edges;
  d["non_manifold_edges"] = h.non_manifold_edges;
  d["misoriented_edges"] = h.misoriented_edges;
  d["components"] = h.components;
  d["self_intersecting_pairs"] = h.self_intersecting_pairs;
  d["signed_volume"] = h.signed_volume;
  d["watertight"] = h.watertight();
  d["closed_solid"] = h.closed_solid();
  d["problems"] = h.problems();
  return d;
}

Mesh mesh_of(const py::handle& vertices, const py::handle& faces, double metres) {
  const Array v = checked_rows(vertices, 3, "vertices");
  const auto f = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(faces);
  if (!f || f.ndim() != 2 || f.shape(1) != 3) throw Error("faces must be an (m, 3) array of vertex indices (triangles)");
  Mesh m;
  m.vertices = points_of(v);
  for (auto& p : m.vertices) p *= metres;
  const long long* q = f.data();
  const auto n = static_cast<long long>(m.vertices.size());
  for (py::ssize_t i = 0; i < f.shape(0); ++i) {
    std::array<int, 3> t{};
    for (int k = 0; k < 3; ++k) {
      const long long idx = q[3 * i + k];
      if (idx < 0 || idx >= n)
        throw Error(fmt::format("face {} names vertex {}, and the mesh has vertices 0 to {}", i, idx, n - 1));
      t[k] = static_cast<int>(idx);
    }
    m.faces.push_back(t);
  }
  if (m.faces.empty()) throw Error("a mesh needs at least one face");
  return m;
}

py::array_t<long long> face_rows(const Mesh& m) {
  py::array_t<long long> a({static_cast<py::ssize_t>(m.faces.size()), py::ssize_t{3}});
  long long* p = a.mutable_data();
  for (std::size_t i = 0; i < m.faces.size(); ++i)
    for (int k = 0; k < 3; ++k) p[3 * i + k] = m.faces[i][k];
  return a;
}

}  // namespace

void bind_mesh(py::module_& m) {
  py::class_<Mesh>(m, "_Mesh")
      .def(py::init([](const py::handle& vertices, const py::handle& faces, double metres) { return mesh_of(vertices, faces, metres); }),
           py::arg("vertices"), py::arg("faces"), py::arg("metres_per_unit"))
      .def_static(
          "load",
          [](const std::string& path, const std::string& units) {
            const InputScope inputs;
            shape::LoadReport report;
            Mesh mesh;
            {
              py::gil_scoped_release release;
              mesh = shape::load_mesh(path, shape::parse_length_unit(units), &report);
            }
            return py::make_tuple(mesh, report.warnings);
          },
          py::arg("path"), py::arg("units"))
      .def("vertices", [](const Mesh& self, double metres) {
        std::vector<Eigen::Vector3d> v = self.vertices;
        for (auto& p : v) p /= metres;
        return rows_of(v);
      })
      .def("faces", &face_rows)
      .def("properties", [](const Mesh& self) { return properties_dict(shape::mesh_properties(self)); })
      .def("health",
           [](const Mesh& self) {
             shape::MeshHealth h;
             {
               py::gil_scoped_release release;
               h = shape::mesh_health(self);
             }
             return health_dict(h);
           })
      .def(
          "repair",
          [](const Mesh& self, double weld, double alpha, double offset, bool allow_wrap, bool force) {
            shape::RepairOptions o;
            o.weld_tolerance = weld, o.alpha = alpha, o.offset = offset, o.allow_wrap = allow_wrap, o.force = force;
            shape::RepairReport r;
            Mesh out;
            {
              py::gil_scoped_release release;
              out = shape::repair_mesh(self, o, &r);
            }
            py::dict d;
            d["actions"] = r.actions;
            d["wrapped"] = r.wrapped;
            d["volume_before"] = r.volume_before;
            d["volume_after"] = r.volume_after;
            d["area_before"] = r.area_before;
            d["area_after"] = r.area_after;
            d["before"] = health_dict(r.before);
            d["after"] = health_dict(r.after);
            return py::make_tuple(out, d);
          },
          py::arg("weld_tolerance"), py::arg("alpha"), py::arg("offset"), py::arg("allow_wrap"), py::arg("force"))
      .def("split", [](const Mesh& self) { return shape::split_solids(self); })
      .def("save", [](const Mesh& self, const std::string& path, const std::string& units) {
        shape::save_mesh(self, path, shape::parse_length_unit(units));
      });
  m.def("_implausible_size_warning", [](const Mesh& mesh, const std::string& units) {
    return shape::implausible_size_warning(mesh, shape::parse_length_unit(units));
  });
}

}  // namespace clumpkit::python
