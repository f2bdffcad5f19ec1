#pragma once
// The point arrays of a VTK XML file (PolyData .vtp or UnstructuredGrid .vtu) as any VTK writer
// writes it: ASCII, binary (base64) or appended (base64 or raw) data, uncompressed or zlib-
// compressed, either byte order, 32- or 64-bit headers, one piece or several (joined in order).
// Parsed by expat; the layout is VTK's "VTK XML file formats" (vtk.org, file-formats).
#include <cstddef>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace clumpkit::dem {

struct VtkPointArrays {
  std::size_t points = 0;                                  // NumberOfPoints over all pieces
  std::vector<double> xyz;                                 // the Points array, 3 a point
  std::map<std::string, std::vector<double>> point_data;  // the wanted PointData arrays found, by Name
  std::map<std::string, int> components;                   // their NumberOfComponents
};

// The Points and those PointData arrays named in `wanted` that the file has, every value finite
// and each array of the piece's length. Throws clumpkit::Error naming `path` and the problem.
VtkPointArrays read_vtk_xml_points(const std::string& text, const std::set<std::string>& wanted, const std::filesystem::path& path);

}  // namespace clumpkit::dem
