#include "clumpkit/study/design.hpp"

#include "clumpkit/error.hpp"

#include <fmt/format.h>

#include <random>

namespace clumpkit::study {

DesignSpec parse_design(const std::string& text) {
  DesignSpec d;
  if (text == "bbd") d.kind = DesignKind::box_behnken;
  else if (text == "ccd") d.kind = DesignKind::central_composite;
  else if (text.rfind("lhs:", 0) == 0) {
    d.kind = DesignKind::latin_hypercube;
    std::size_t used = 0;
    try {
      d.points = std::stoi(text.substr(4), &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != text.size() - 4 || d.points < 2 || d.points > 1000)
      throw Error(fmt::format("design '{}': a Latin hypercube needs its point count, 2 to 1000 (lhs:20)", text));
  } else {
    throw Error(fmt::format("design '{}' is unknown; use bbd (Box-Behnken), ccd (face-centred central composite) or "
                            "lhs:K (a Latin hypercube of K points)",
                            text));
  }
  return d;
}

std::string design_name(const DesignSpec& d) {
  switch (d.kind) {
    case DesignKind::box_behnken: return "Box-Behnken";
    case DesignKind::central_composite: return "face-centred central composite";
    case DesignKind::latin_hypercube: return fmt::format("Latin hypercube of {} points", d.points);
  }
  return "?";
}

int quadratic_terms(int k) { return 1 + 2 * k + k * (k - 1) / 2; }

std::vector<double> natural_values(const std::vector<Factor>& factors, const std::vector<double>& coded) {
  std::vector<double> v;
  for (std::size_t i = 0; i < factors.size(); ++i) v.push_back(factors[i].natural(coded[i]));
  return v;
}

std::vector<std::vector<double>> design_points(const DesignSpec& d, int k) {
  if (k < 1 || k > 10) throw Error(fmt::format("a design needs 1 to 10 factors (got {})", k));
  if (d.centre_points < 0 || d.centre_points > 100) throw Error("use 0 to 100 centre points");
  std::vector<std::vector<double>> x;
  switch (d.kind) {
    case DesignKind::box_behnken:
      // Pairs at (+-1, +-1), the rest 0: beyond 5 factors the textbook design uses balanced
      // incomplete blocks of three, not pairs, and for 2 the four corners cannot tell x1^2 from x2^2.
      if (k < 3 || k > 5)
        throw Error(fmt::format("a Box-Behnken design is defined here for 3 to 5 factors (got {}); use --design ccd{}", k,
                                k < 3 ? " for 1 or 2 factors" : " or lhs:K"));
      for (int i = 0; i < k; ++i)
        for (int j = i + 1; j < k; ++j)
          for (const double a : {-1.0, 1.0})
            for (const double b : {-1.0, 1.0}) {
              std::vector<double> p(k, 0.0);
              p[i] = a, p[j] = b;
              x.push_back(p);
            }
      break;
    case DesignKind::central_composite:
      for (int m = 0; m < (1 << k); ++m) {
        std::vector<double> p(k);
        for (int i = 0; i < k; ++i) p[i] = (m >> i & 1) ? 1.0 : -1.0;
        x.push_back(p);
      }
      for (int i = 0; i < k && k > 1; ++i)  // one factor: the face centres are the corners
        for (const double a : {-1.0, 1.0}) {
          std::vector<double> p(k, 0.0);
          p[i] = a;
          x.push_back(p);
        }
      break;
    case DesignKind::latin_hypercube: {
      if (d.points < 2) throw Error("a Latin hypercube needs at least 2 points");
      std::mt19937_64 rng(d.seed);  // its output is fixed by the standard; the shuffle below is ours
      std::vector<std::vector<int>> strata(k, std::vector<int>(d.points));
      for (auto& s : strata) {
        for (int i = 0; i < d.points; ++i) s[i] = i;
        for (int i = d.points - 1; i > 0; --i) std::swap(s[i], s[rng() % static_cast<std::uint64_t>(i + 1)]);  // Fisher-Yates
      }
      for (int r = 0; r < d.points; ++r) {
        std::vector<double> p(k);
        for (int i = 0; i < k; ++i) p[i] = -1 + (2 * strata[i][r] + 1.0) / d.points;  // the stratum's middle
        x.push_back(p);
      }
      break;
    }
  }
  for (int c = 0; c < d.centre_points; ++c) x.push_back(std::vector<double>(k, 0.0));
  if (static_cast<int>(x.size()) < quadratic_terms(k))
    throw Error(fmt::format("the {} has {} runs for {} factors, fewer than the {} coefficients of a quadratic surface; use "
                            "more points or centre points",
                            design_name(d), x.size(), k, quadratic_terms(k)));
  return x;
}

}  // namespace clumpkit::study
