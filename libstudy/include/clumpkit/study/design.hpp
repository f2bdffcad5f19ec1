#pragma once
// Designed experiments over a box of factors (calibration, issue 16): the points of a
// Box-Behnken, a face-centred central composite or a Latin hypercube design, in coded units
// (each factor in [-1, 1]) and in the factors' own units.
#include <cstdint>
#include <string>
#include <vector>

namespace clumpkit::study {

// A factor: a piling-config key ("seed_seed.friction") and its range.
struct Factor {
  std::string key;
  double lo = 0, hi = 0;
  double natural(double coded) const { return 0.5 * (lo + hi) + 0.5 * (hi - lo) * coded; }  // x = mid + half-range * u
  double coded(double natural) const { return (2 * natural - lo - hi) / (hi - lo); }
};

// A coded point in the factors' own units.
std::vector<double> natural_values(const std::vector<Factor>& factors, const std::vector<double>& coded);

enum class DesignKind { box_behnken, central_composite, latin_hypercube };

struct DesignSpec {
  DesignKind kind = DesignKind::box_behnken;
  int points = 0;         // Latin hypercube: K points (besides the centre points)
  int centre_points = 3;  // replicates of the centre, for the pure error and the lack-of-fit test
  std::uint64_t seed = 1; // Latin hypercube's permutations
};

// "bbd", "ccd" or "lhs:K"; an unknown name is an error naming the choices.
DesignSpec parse_design(const std::string& text);
std::string design_name(const DesignSpec& d);

// Coded points, one row per run, the centre points last. Box-Behnken (3-5 factors): for every
// pair of factors the four (+-1, +-1) with the others at 0 (12, 24, 40 runs, as the textbook
// tables: Box & Behnken 1960; Montgomery, Design and Analysis of Experiments, Table 11.9);
// central composite, face-centred: the 2^k corners and the 2k face centres (+-1 on one axis;
// for one factor they are the corners, so its design is -1, +1 and the centre);
// Latin hypercube: K points, each factor's range cut into K equal strata, one point in each,
// at the stratum's middle, the strata paired by random permutations. Throws clumpkit::Error
// for a design that cannot fit a quadratic surface in that many factors.
std::vector<std::vector<double>> design_points(const DesignSpec& d, int factors);

// The coefficients of a full quadratic surface in k factors: 1 + 2k + k(k - 1)/2.
int quadratic_terms(int factors);

}  // namespace clumpkit::study
