#include "piling/piling_walls.hpp"

namespace clumpkit::dem {
namespace {

// x from x0 to x1, y from 0 to W, at height z: two triangles.
PilingWall panel(const std::string& name, double x0, double x1, double W, double z) {
  return {name, {{x0, 0, z}, {x1, 0, z}, {x1, W, z}, {x0, W, z}}, {{{0, 1, 2}}, {{0, 2, 3}}}};
}

// The top face from x_out (the box wall) to x_in (the opening) at height z, and the edge face at
// x_in from z down to z - drop: four triangles sharing the rim edge.
PilingWall plate(const std::string& name, double x_out, double x_in, double W, double z, double drop) {
  return {name,
          {{x_out, 0, z}, {x_in, 0, z}, {x_in, W, z}, {x_out, W, z}, {x_in, 0, z - drop}, {x_in, W, z - drop}},
          {{{0, 1, 2}}, {{0, 2, 3}}, {{1, 4, 5}}, {{1, 5, 2}}}};
}

}  // namespace

std::vector<PilingWall> piling_walls(const PilingConfig& c) {
  const double L = c.L(), W = c.W(), z = c.divider(), a = c.plate(), low = z - c.panel_gap;
  return {plate("plateL", 0, a, W, z, c.panel_gap), plate("plateR", L, L - a, W, z, c.panel_gap),
          panel("panelL", a, 0.5 * L, W, low), panel("panelR", 0.5 * L, L - a, W, low)};
}

}  // namespace clumpkit::dem
