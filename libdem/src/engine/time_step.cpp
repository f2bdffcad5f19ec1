#include "clumpkit/dem/engine/time_step.hpp"

#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump_metrics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

namespace clumpkit::dem {

TimeStepEstimate estimate_time_step(const World& w, double impact_speed) {
  TimeStepEstimate e{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  for (const auto& s : w.spheres) {
    const Material& m = w.materials[s.material];
    const Body& b = w.bodies[s.body];
    e.rayleigh = std::min(e.rayleigh, shape::rayleigh_time_step(s.radius, m.density, m.elastic.shear_modulus(),
                                                                m.elastic.poisson_ratio));
    if (impact_speed > 0) {
      const double E = effective_youngs(m.elastic, m.elastic);
      e.hertz = std::min(e.hertz, hertz_contact_time(b.mass / 2, s.radius / 2, E, impact_speed));
    }
  }
  return e;
}

double overlap_limit(double floor, double body_mass, double r_min, const ElasticProperties& seed, double impact_speed) {
  const double E = 1 / ((1 - seed.poisson_ratio * seed.poisson_ratio) / seed.youngs_modulus);  // against a rigid wall
  return std::max(floor, 1.5 * hertz_max_overlap(body_mass, r_min, E, impact_speed) / r_min);
}

void check_time_step(const World& w, double dt, double max_fraction, double impact_speed, bool force) {
  if (!(dt > 0)) throw Error(fmt::format("time step {} s must be positive", dt));
  const TimeStepEstimate e = estimate_time_step(w, impact_speed);
  if (!force && dt > max_fraction * e.rayleigh)
    throw Error(fmt::format("time step {:.3g} s is {:.0f} % of the Rayleigh step {:.3g} s (smallest sphere), beyond "
                            "the safe {:.0f} %; use dt <= {:.3g} s, or force it if you know better",
                            dt, 100 * dt / e.rayleigh, e.rayleigh, 100 * max_fraction, max_fraction * e.rayleigh));
  if (!force && dt > 0.1 * e.hertz)
    throw Error(fmt::format("time step {:.3g} s resolves a Hertz contact ({:.3g} s at {:.3g} m/s) in fewer than 10 "
                            "steps; use dt <= {:.3g} s", dt, e.hertz, impact_speed, 0.1 * e.hertz));
}

}  // namespace clumpkit::dem
