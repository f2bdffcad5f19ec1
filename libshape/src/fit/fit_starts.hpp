#pragma once
// The fit's starting layouts: candidate balls inside the mesh, the greedy cover built from them,
// a greedy packing of disjoint balls (for clumps whose spheres must not overlap) and k-means
// centres. A layout is x = [c_x, c_y, c_z, r] per sphere.
#include "../random.hpp"

#include <Eigen/Dense>

#include <cstdint>
#include <vector>

namespace clumpkit::shape::fit {

struct Candidate {
  Eigen::Vector3d centre;
  double radius;  // the largest ball at centre within the containment tolerance
};

using Bitset = std::vector<std::uint64_t>;

// Which of `points` lie in each candidate's ball of radius min(candidate radius, cap); cap <= 0: no cap.
std::vector<Bitset> ball_covers(const std::vector<Candidate>& candidates, const std::vector<Eigen::Vector3d>& points,
                                double cap);

// n times, the candidate ball of at least min_radius that covers the most not-yet-covered
// points (ties: the larger ball); each sphere gets `radius` when it is > 0, else the candidate's.
std::vector<double> greedy_cover(const std::vector<Candidate>& candidates, const std::vector<Bitset>& covers, int n,
                                 double min_radius, double radius);

// Up to n balls that do not overlap, one at a time: with free radii the largest ball (at least
// min_radius, at most cap) that fits at a candidate centre beside those chosen, which covers the
// most new volume a disjoint ball can (its own); with one fixed radius the candidate that packs
// tightest against those chosen, starting at the extremity farthest from the candidates' mean.
// Fewer than n when no more fit.
std::vector<double> disjoint_packing(const std::vector<Candidate>& candidates, int n, double min_radius, double radius,
                                     double cap = 1e300);

// With free radii: the packing under the largest cap (from the largest candidate down in x0.9
// steps to min_radius) at which n disjoint balls fit: without a cap the first balls take the
// middle and leave no room for the rest. Fewer than n when n do not fit even at min_radius.
std::vector<double> capped_packing(const std::vector<Candidate>& candidates, int n, double min_radius, double radius);

// Lloyd's k-means on `points` (k-means++ seeding): n evenly spread centres.
std::vector<Eigen::Vector3d> kmeans_centres(const std::vector<Eigen::Vector3d>& points, int n, Random& rng);

}  // namespace clumpkit::shape::fit
