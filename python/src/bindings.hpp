#pragma once
// The C++ side of `import clumpkit`: thin wrappers the pure-Python package builds its API on.
// Arrays cross as numpy arrays (float64, C order); lengths are SI (metres) on this side.
#include "clumpkit/shape/mesh.hpp"
#include "clumpkit/shape/sphere_union.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

namespace clumpkit::python {

namespace py = pybind11;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// An (n, columns) float64 array of `what`, checked: two dimensions, `columns` wide, finite.
Array checked_rows(const py::handle& a, py::ssize_t columns, const std::string& what);
// Rows of an (n, k) array as vectors, and back.
std::vector<Eigen::Vector3d> points_of(const Array& a);
Array rows_of(const std::vector<Eigen::Vector3d>& points);
// Spheres as an (n, 4) array x, y, z, r and back.
std::vector<shape::Sphere> spheres_of(const py::handle& a, const std::string& what);
Array sphere_rows(const std::vector<shape::Sphere>& spheres);

void bind_mesh(py::module_& m);
void bind_clump(py::module_& m);
void bind_pile(py::module_& m);

}  // namespace clumpkit::python
