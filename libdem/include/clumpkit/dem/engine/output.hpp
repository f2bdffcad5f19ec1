#pragma once
// Run output: VTP frames (spheres with radius, body id, velocity) with a .pvd series for
// ParaView, and a CSV time series. Files are written whole (temporary name, then rename).
#include "clumpkit/dem/engine/world.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace clumpkit::dem {

std::string spheres_vtp(const World& w);
std::string walls_vtp(const World& w);  // mesh walls as polygons, where the world has any

class FrameSeries {
public:
  FrameSeries(std::filesystem::path dir, std::string prefix, std::vector<double> times = {});
  void write(const World& w);  // frame_NNNNN.vtp, and the .pvd index rewritten
  std::size_t frames() const { return times_.size(); }
  const std::vector<double>& times() const { return times_; }

private:
  std::filesystem::path dir_;
  std::string prefix_;
  std::vector<double> times_;
};

// CSV columns: time, kinetic energy, contacts, max overlap / radius, the force on each plane and
// on each mesh wall.
std::string time_series_header(const World& w);
std::string time_series_row(const World& w);

}  // namespace clumpkit::dem
