#include "fit_starts.hpp"

#include <algorithm>
#include <bit>
#include <limits>

namespace clumpkit::shape::fit {

std::vector<Bitset> ball_covers(const std::vector<Candidate>& candidates, const std::vector<Eigen::Vector3d>& points,
                                double cap) {
  const std::size_t words = (points.size() + 63) / 64;
  std::vector<Bitset> covers(candidates.size(), Bitset(words, 0));
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    const double r = cap > 0 ? std::min(cap, candidates[c].radius) : candidates[c].radius;
    for (std::size_t s = 0; s < points.size(); ++s)
      if ((points[s] - candidates[c].centre).squaredNorm() <= r * r) covers[c][s / 64] |= std::uint64_t(1) << (s % 64);
  }
  return covers;
}

std::vector<double> greedy_cover(const std::vector<Candidate>& candidates, const std::vector<Bitset>& covers, int n,
                                 double min_radius, double radius) {
  Bitset covered(covers.front().size(), 0);
  std::vector<char> used(candidates.size(), 0);
  std::vector<double> x;
  for (int s = 0; s < n; ++s) {
    std::size_t best = 0;
    long best_gain = -1;
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      if (used[c] || candidates[c].radius < min_radius) continue;
      long gain = 0;
      for (std::size_t w = 0; w < covered.size(); ++w) gain += std::popcount(covers[c][w] & ~covered[w]);
      if (gain > best_gain || (gain == best_gain && candidates[c].radius > candidates[best].radius)) {
        best_gain = gain;
        best = c;
      }
    }
    used[best] = 1;
    for (std::size_t w = 0; w < covered.size(); ++w) covered[w] |= covers[best][w];
    const Candidate& c = candidates[best];
    x.insert(x.end(), {c.centre.x(), c.centre.y(), c.centre.z(), radius > 0 ? radius : c.radius});
  }
  return x;
}

std::vector<double> disjoint_packing(const std::vector<Candidate>& candidates, int n, double min_radius, double radius,
                                     double cap) {
  // room[c]: the largest ball at candidate c inside the mesh (and the cap) and clear of the balls chosen.
  std::vector<double> room(candidates.size());
  for (std::size_t c = 0; c < candidates.size(); ++c) room[c] = std::min(cap, candidates[c].radius);
  const double need = radius > 0 ? radius : min_radius;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& c : candidates) mean += c.centre / static_cast<double>(candidates.size());
  std::vector<double> x;
  for (int s = 0; s < n; ++s) {
    std::size_t best = candidates.size();
    double score = -std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      if (room[c] < need) continue;
      // free radii: the largest ball; one radius: the tightest fit (least room to spare), the
      // first ball at the far end
      const double k = radius <= 0 ? room[c] : s == 0 ? (candidates[c].centre - mean).norm() : -(room[c] - radius);
      if (k > score) score = k, best = c;
    }
    if (best == candidates.size()) break;
    const Candidate& b = candidates[best];
    const double r = radius > 0 ? radius : room[best];
    x.insert(x.end(), {b.centre.x(), b.centre.y(), b.centre.z(), r});
    for (std::size_t c = 0; c < candidates.size(); ++c)
      room[c] = std::min(room[c], (candidates[c].centre - b.centre).norm() - r);
  }
  return x;
}

std::vector<double> capped_packing(const std::vector<Candidate>& candidates, int n, double min_radius, double radius) {
  if (radius > 0) return disjoint_packing(candidates, n, min_radius, radius);
  double cap = 0;
  for (const auto& c : candidates) cap = std::max(cap, c.radius);
  std::vector<double> x;
  for (; cap >= min_radius; cap *= 0.9)
    if (x = disjoint_packing(candidates, n, min_radius, 0, cap); static_cast<int>(x.size() / 4) == n) return x;
  return disjoint_packing(candidates, n, min_radius, 0, min_radius);
}

std::vector<Eigen::Vector3d> kmeans_centres(const std::vector<Eigen::Vector3d>& pts, int n, Random& rng) {
  std::vector<Eigen::Vector3d> c{pts[static_cast<std::size_t>(rng.uniform() * pts.size()) % pts.size()]};
  std::vector<double> d2(pts.size(), 1e300);
  while (static_cast<int>(c.size()) < n) {
    double total = 0;
    for (std::size_t k = 0; k < pts.size(); ++k) total += d2[k] = std::min(d2[k], (pts[k] - c.back()).squaredNorm());
    double pick = rng.uniform() * total;
    std::size_t k = 0;
    while (k + 1 < pts.size() && (pick -= d2[k]) > 0) ++k;
    c.push_back(pts[k]);
  }
  std::vector<int> owner(pts.size());
  for (int it = 0; it < 20; ++it) {
    for (std::size_t k = 0; k < pts.size(); ++k) {
      double best = 1e300;
      for (int j = 0; j < n; ++j)
        if (const double e = (pts[k] - c[j]).squaredNorm(); e < best) best = e, owner[k] = j;
    }
    std::vector<Eigen::Vector3d> sum(n, Eigen::Vector3d::Zero());
    std::vector<int> count(n, 0);
    for (std::size_t k = 0; k < pts.size(); ++k) sum[owner[k]] += pts[k], ++count[owner[k]];
    for (int j = 0; j < n; ++j)
      if (count[j] > 0) c[j] = sum[j] / count[j];
  }
  return c;
}

}  // namespace clumpkit::shape::fit
