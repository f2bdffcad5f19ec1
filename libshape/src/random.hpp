#pragma once
// Seeded, portable random numbers (the standard distributions differ between libraries).
#include <cstdint>
#include <random>

namespace clumpkit::shape {

class Random {
public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

private:
  std::mt19937_64 engine_;
};

}  // namespace clumpkit::shape
