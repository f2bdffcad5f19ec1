#pragma once
// The threading helpers of libdem's loops: how many threads a world runs on, and loops over
// contiguous runs of indices that give the same result on any thread count.
#include "clumpkit/dem/engine/world.hpp"

#include <omp.h>

#include <algorithm>
#include <cstddef>

namespace clumpkit::dem {

// Loops shorter than this run on one thread: a parallel region costs more than it saves.
constexpr std::size_t parallel_min = 512;
inline int thread_count(const World& w) { return w.threads > 0 ? w.threads : omp_get_max_threads(); }

// f(i) for i in [0, n), on nt threads when n is long enough (OpenMP, one contiguous run per
// thread, the same run in every loop: with the bodies sorted by place (sort_bodies) each
// thread keeps its region of space, and its data in its own cache);
// returns the largest value f returned (0 if none): max is exact, so the result does not
// depend on the thread count.
template <class F>
double parallel_for_max(std::size_t n, int nt, F&& f) {
  double m = 0;
  if (nt <= 1 || n < parallel_min) {
    for (std::size_t i = 0; i < n; ++i) m = std::max(m, f(i));
    return m;
  }
#pragma omp parallel for num_threads(nt) schedule(static) reduction(max : m)
  for (std::size_t i = 0; i < n; ++i) m = std::max(m, f(i));
  return m;
}

// f(i) for i in [0, n), in parallel as above.
template <class F>
void parallel_for(std::size_t n, int nt, F&& f) {
  parallel_for_max(n, nt, [&](std::size_t i) {
    f(i);
    return 0.0;
  });
}

}  // namespace clumpkit::dem
