#pragma once
// Size families: a clump scaled whole by a set of factors, each with its number fraction. One
// source for `clumpkit export --sizes` and the size classes of the piling test (both engines).
#include <string>
#include <utility>
#include <vector>

namespace clumpkit::shape {

struct SizeClass {
  double scale = 1;     // length factor
  double fraction = 1;  // number fraction
};

// `bins` equal-probability bins of the normal distribution N(mean, sd), each at its median
// mean + sd z((k + 1/2) / bins). Throws clumpkit::Error for a bad mean, sd or bin count, or a
// class of non-positive size.
std::vector<SizeClass> normal_size_classes(double mean, double sd, int bins);

// "0.9,1,1.1" (equal number fractions) or "normal:MEAN,SD,BINS"; errors name `what` (e.g. "--sizes").
std::vector<SizeClass> parse_size_family(const std::string& spec, const std::string& what = "--sizes");

inline constexpr int max_size_classes = 1000;  // more classes than this are refused (they add nothing but templates)

}  // namespace clumpkit::shape
