#include "liggghts/liggghts_deck.hpp"

#include "clumpkit/error.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace clumpkit::dem::deck {
namespace {

// Primes above 10000, as LIGGGHTS requires of its seeds: one per size class (their Monte Carlo,
// skipped by use_density).
constexpr long class_primes[] = {15485863, 15485867, 32452843, 32452867, 49979687, 49979693, 67867967, 67867979};
constexpr int max_classes = 8;

bool is_prime(long n) {
  if (n < 2) return false;
  for (long d = 2; d * d <= n; ++d)
    if (n % d == 0) return false;
  return true;
}

// The smallest prime >= n (trial division: n stays below ~1e9 here).
long prime_at_least(long n) {
  while (!is_prime(n)) ++n;
  return n;
}

// A per-type-pair matrix, row-major: (1, k) and (k, 1) the seed's value with type k.
std::string pair_matrix(const std::vector<double>& seed_with) {
  const std::size_t n = seed_with.size();
  std::string s = fmt::format("{}", n);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) s += fmt::format(" {}", a == 0 ? seed_with[b] : b == 0 ? seed_with[a] : seed_with[0]);
  return s;
}

}  // namespace

SizeClasses size_classes(const shape::Clump& clump, const std::vector<double>& scales, std::uint64_t seed) {
  const int classes = static_cast<int>(scales.size());
  if (classes > max_classes)
    throw Error(fmt::format("a LIGGGHTS deck takes at most {} size classes (seed.size_classes is {})", max_classes, classes));
  SizeClasses out;
  std::string dist;
  for (int k = 0; k < classes; ++k) {
    out.lines += liggghts_template_fix(fmt::format("pts{}", k + 1), class_primes[k], clump, scales[k], k + 1);
    dist += fmt::format(" pts{} {:g}", k + 1, 1.0 / classes);
  }
  const long distribution = prime_at_least(10007 + 1000 * static_cast<long>(seed % 1000000));
  out.insertion_seed = prime_at_least(distribution + 1);
  out.lines += fmt::format("fix pdd1 all particledistribution/discrete {} {}{}\n", distribution, classes, dist);
  return out;
}

ContactModel contact_model(const std::vector<ElasticProperties>& types, const std::vector<Interaction>& seed_with, RollingModel rolling) {
  if (rolling == RollingModel::standard)
    throw Error("LIGGGHTS has no EDEM 'standard' rolling model; use simulation.rolling_model = \"cdt\" or \"epsd\" with the LIGGGHTS engine");
  const auto column = [&](double Interaction::*field) {
    std::vector<double> v;
    for (const auto& i : seed_with) v.push_back(i.*field);
    return pair_matrix(v);
  };
  ContactModel m;
  std::string E = "fix m1 all property/global youngsModulus peratomtype", nu = "fix m2 all property/global poissonsRatio peratomtype";
  for (const auto& t : types) E += fmt::format(" {:.9g}", t.youngs_modulus), nu += fmt::format(" {}", t.poisson_ratio);
  m.lines = E + "\n" + nu + "\n";
  m.lines += "fix m3 all property/global coefficientRestitution peratomtypepair " + column(&Interaction::restitution) + "\n";
  m.lines += "fix m4 all property/global coefficientFriction peratomtypepair " + column(&Interaction::friction) + "\n";
  m.model = "model hertz tangential history";
  if (rolling != RollingModel::none) {
    m.lines += "fix m5 all property/global coefficientRollingFriction peratomtypepair " + column(&Interaction::rolling_friction) + "\n";
    if (rolling == RollingModel::epsd)
      m.lines += "fix m6 all property/global coefficientRollingViscousDamping peratomtypepair " + column(&Interaction::rolling_damping) + "\n";
    m.model += rolling == RollingModel::epsd ? " rolling_friction epsd" : " rolling_friction cdt";
  }
  m.lines += fmt::format("pair_style gran {}\npair_coeff * *\n", m.model);
  return m;
}

std::string multisphere_file(const shape::Clump& clump) {
  std::string spheres;
  for (const auto& s : clump.spheres)
    spheres += fmt::format("{:.17g} {:.17g} {:.17g} {:.17g}\n", s.centre.x(), s.centre.y(), s.centre.z(), s.radius);
  return spheres;
}

std::string stl(const std::string& name, const std::vector<Eigen::Vector3d>& v, const std::vector<std::array<int, 3>>& t) {
  std::string s = "solid " + name + "\n";
  for (const auto& f : t) {
    const Eigen::Vector3d n = (v[f[1]] - v[f[0]]).cross(v[f[2]] - v[f[0]]).normalized();
    s += fmt::format(" facet normal {:.9g} {:.9g} {:.9g}\n  outer loop\n", n.x(), n.y(), n.z());
    for (int k : f) s += fmt::format("   vertex {:.17g} {:.17g} {:.17g}\n", v[k].x(), v[k].y(), v[k].z());
    s += "  endloop\n endfacet\n";
  }
  return s + "endsolid " + name + "\n";
}

std::string rest_thermo(double time_step, long check) {
  return fmt::format("timestep {:.9g}\nvariable vrms equal sqrt(2*ke/(mass(all)+1e-30))\nvariable st equal step\n"
                     "thermo_style custom step atoms ke v_vrms\nthermo {}\n",
                     time_step, check);
}

std::string rest_loop(const std::string& label, long check, double rest_speed, long max_steps) {
  return fmt::format("label {0}\nrun {1}\nif \"${{vrms}} > {2} && ${{st}} < {3}\" then \"jump SELF {0}\"\n", label, check, rest_speed, max_steps);
}

ThermoTail read_thermo_tail(const std::filesystem::path& log) {
  std::ifstream in(log);
  ThermoTail t;
  t.last_vrms = NAN;
  long previous = -1;
  for (std::string line; std::getline(in, line);) {
    std::stringstream ss(line);
    long step, atoms;
    double ke, v;
    if (!(ss >> step >> atoms >> ke >> v)) continue;
    if (previous >= 0 && step > previous) t.sphere_steps += atoms * (step - previous);
    previous = step, t.last_step = step, t.last_vrms = v;
  }
  return t;
}

void run_deck(const LiggghtsOptions& o, const std::string& input) {
  const std::string cmd = fmt::format("cd '{}' && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -np {} "
                                      "'{}' -in {} -log log.liggghts > run.out 2>&1",
                                      o.dir.string(), o.processes, o.executable, input);
  if (std::system(cmd.c_str()) != 0)
    throw Error(fmt::format("LIGGGHTS failed; see {} and {}", (o.dir / "log.liggghts").string(), (o.dir / "run.out").string()));
}

}  // namespace clumpkit::dem::deck
