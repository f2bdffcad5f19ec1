#pragma once
// The piling box's steel walls as triangle meshes, one geometry for the native run and the
// LIGGGHTS deck: the two fixed plates and the two panels that open beneath them.
#include "clumpkit/dem/piling/piling.hpp"

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace clumpkit::dem {

struct PilingWall {
  std::string name;  // plateL, plateR, panelL, panelR (the deck's STL names)
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};

// In this order (the native world's meshes 0-3; 2 and 3 are the panels open_panels moves):
// each plate is its top face at the divider and, at its inner edge, a face down to the panels'
// level, as a plate of that thickness has: without it a seed lying on a panel beside the plate
// slides its edge under the plate's rim (panel_gap, 0.6 mm, is thinner than a seed) and is
// crushed there, and the opening panels drag seeds under the plates instead of scraping them off.
std::vector<PilingWall> piling_walls(const PilingConfig& c);

}  // namespace clumpkit::dem
