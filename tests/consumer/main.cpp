// Links the installed libraries: the exact union of two spheres against its closed form, and a
// piling config read through libdem.
#include "clumpkit/dem/piling/piling.hpp"
#include "clumpkit/shape/sphere_union.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

int main() {
  const double r = 1e-3, d = 1.2e-3;
  const auto u = clumpkit::shape::union_properties({{{0, 0, 0}, r}, {{d, 0, 0}, r}});
  const double lens = std::numbers::pi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12;  // the shared lens
  const double volume = 2 * 4.0 / 3.0 * std::numbers::pi * r * r * r - lens;
  const auto quick = clumpkit::dem::quick_piling_config();
  std::printf("union volume %.12g, closed form %.12g (error bound %.2g); quick box scale %g\n", u.volume, volume, u.relative_error,
              quick.scale);
  return std::abs(u.volume / volume - 1) <= u.relative_error && quick.scale > 0 ? 0 : 1;
}
