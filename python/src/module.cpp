// The extension module clumpkit._clumpkit: the array conversions, the exceptions, and the
// bindings of each part (bind_mesh.cpp, bind_clump.cpp, bind_pile.cpp).
#include "bindings.hpp"

#include "clumpkit/error.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

namespace clumpkit::python {

Array checked_rows(const py::handle& a, py::ssize_t columns, const std::string& what) {
  Array arr;
  try {
    arr = Array::ensure(a);
  } catch (const py::error_already_set&) {
    arr = Array();
  }
  if (!arr || arr.ndim() != 2 || arr.shape(1) != columns)
    throw Error(fmt::format("{} must be an (n, {}) array of numbers{}", what, columns,
                            arr ? fmt::format(" (got {} dimensions{})", arr.ndim(),
                                              arr.ndim() == 2 ? fmt::format(", {} columns", arr.shape(1)) : std::string())
                                : std::string()));
  const double* p = arr.data();
  for (py::ssize_t k = 0; k < arr.size(); ++k)
    if (!std::isfinite(p[k])) throw Error(fmt::format("{} holds a non-finite number at row {}", what, k / columns));
  return arr;
}

std::vector<Eigen::Vector3d> points_of(const Array& a) {
  std::vector<Eigen::Vector3d> v(static_cast<std::size_t>(a.shape(0)));
  const double* p = a.data();
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = {p[3 * i], p[3 * i + 1], p[3 * i + 2]};
  return v;
}

Array rows_of(const std::vector<Eigen::Vector3d>& points) {
  Array a({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  double* p = a.mutable_data();
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < 3; ++k) p[3 * i + k] = points[i][k];
  return a;
}

std::vector<shape::Sphere> spheres_of(const py::handle& a, const std::string& what) {
  const Array arr = checked_rows(a, 4, what);
  std::vector<shape::Sphere> s(static_cast<std::size_t>(arr.shape(0)));
  const double* p = arr.data();
  for (std::size_t i = 0; i < s.size(); ++i) {
    s[i] = {{p[4 * i], p[4 * i + 1], p[4 * i + 2]}, p[4 * i + 3]};
    if (!(s[i].radius > 0)) throw Error(fmt::format("{}: sphere {} has radius {:g}; radii must be positive", what, i, s[i].radius));
  }
  return s;
}

Array sphere_rows(const std::vector<shape::Sphere>& spheres) {
  Array a({static_cast<py::ssize_t>(spheres.size()), py::ssize_t{4}});
  double* p = a.mutable_data();
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    for (int k = 0; k < 3; ++k) p[4 * i + k] = spheres[i].centre[k];
    p[4 * i + 3] = spheres[i].radius;
  }
  return a;
}

}  // namespace clumpkit::python

PYBIND11_MODULE(_clumpkit, m) {
  namespace py = pybind11;
  m.doc() = "clumpkit's C++ core; use the clumpkit package, not this module";
  // clumpkit::Error is bad input (the message names the problem and the fix): ValueError, or
  // OSError where the file system refused.
  static py::exception<clumpkit::Error> error(m, "Error", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const clumpkit::Error& e) {
      error(e.what());
    } catch (const std::filesystem::filesystem_error& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });
  clumpkit::python::bind_mesh(m);
  clumpkit::python::bind_clump(m);
  clumpkit::python::bind_pile(m);
}
