#pragma once
// The one place where each kind of physical value is bounded. The CLI, the TOML readers and the
// clump-file reader check a value with the bound of its kind, under the name the user gave it (a
// flag or a key), so a bound lives once and every door refuses the same nonsense.
#include "clumpkit/error.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string_view>

namespace clumpkit {

struct Bound {
  double lo, hi;     // closed interval
  const char* unit;  // as printed after the numbers ("" for none)
  const char* why;   // what the bound protects, printed with the refusal
};

// Densities of granular solids, foams to metals.
inline constexpr Bound density_bound{1.0, 1e5, "kg/m^3", "a density of a solid"};
// Shear moduli from soft gels (1 kPa) to diamond.
inline constexpr Bound shear_modulus_bound{1e3, 1e13, "Pa", "a shear modulus of a solid"};
// Young's moduli: E = 2G(1 + nu) over the shear-modulus and Poisson-ratio bounds.
inline constexpr Bound youngs_modulus_bound{2e3, 3e13, "Pa", "a Young's modulus of a solid"};
// Poisson ratios of isotropic solids used in the Hertz and Rayleigh formulas; 0.5 is incompressible.
inline constexpr Bound poisson_ratio_bound{0.0, 0.49, "", "a Poisson ratio of a compressible solid"};
// Particle masses: a pollen grain (1e-12 kg) to a boulder (1e4 kg).
inline constexpr Bound particle_mass_bound{1e-15, 1e4, "kg", "the mass of one particle"};
// Dimensions of a seed or grain: 1 um to 10 m.
inline constexpr Bound seed_dimension_bound{1e-6, 10.0, "m", "a seed dimension"};
// Radii of a clump's largest sphere: 0.1 um (a powder) to 10 m (a boulder).
inline constexpr Bound sphere_radius_bound{1e-7, 10.0, "m", "a sphere radius"};
// Gravity: up to 10,000 g (a geotechnical centrifuge reaches a few hundred).
inline constexpr Bound gravity_bound{0.0, 1e5, "m/s^2", "a gravity (up to 10,000 g)"};
// Speeds of granular bodies and walls: up to 10 km/s (a light-gas gun's projectile).
inline constexpr Bound speed_bound{0.0, 1e4, "m/s", "a speed"};
// Length scale factors of an export (mass x s^3, inertia x s^5 must stay finite): 1e-6 to 1e6.
inline constexpr Bound length_scale_bound{1e-6, 1e6, "", "a length scale factor"};
// Box scales of the piling test: 1 is the laboratory's box; seeds keep their size.
inline constexpr Bound box_scale_bound{1e-3, 100.0, "", "a box scale (1: the laboratory's box)"};
// Threads of a fit or a DEM run: 0 (every core) to 256 (libgomp crashed on 100000).
inline constexpr Bound thread_count_bound{0, 256, "", "a thread count (0: every core)"};
// Weights of the fit objective's terms (0 switches a term off).
inline constexpr Bound objective_weight_bound{0.0, 1e6, "", "a weight of the fit objective"};

// x if it is finite and within b; otherwise clumpkit::Error naming `name`, the bound and the value.
inline double checked(double x, const Bound& b, std::string_view name) {
  if (std::isfinite(x) && x >= b.lo && x <= b.hi) return x;
  const std::string unit = *b.unit ? std::string(" ") + b.unit : "";
  throw Error(fmt::format("{} must be {} from {:g} to {:g}{} (got {})", name, b.why, b.lo, b.hi, unit, x));
}

}  // namespace clumpkit
