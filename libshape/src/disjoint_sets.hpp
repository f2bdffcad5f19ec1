#pragma once
// Union-find over 0..n-1 with path halving (private to libshape/src): mesh components, hole
// loops, wrapped shells.
#include <numeric>
#include <vector>

namespace clumpkit::shape {

class DisjointSets {
public:
  explicit DisjointSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int find(int i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  void join(int a, int b) { parent_[find(a)] = find(b); }

private:
  std::vector<int> parent_;
};

}  // namespace clumpkit::shape
