#pragma once
// The fit's constraints: containment (no sphere past the surface by more than a tolerance) and,
// for breakable clumps, no two spheres overlapping; each as a smooth exterior penalty for the
// optimiser and as an exact step on the result.
#include "../mesh_oracle.hpp"
#include "fit_starts.hpp"

#include <Eigen/Dense>

#include <vector>

namespace clumpkit::shape::fit {

// P = sum_i sum_q max(0, r_i - |c_i - q| - tol)^2 / (M r_eq^2) over the M surface samples q: no
// sample deeper than tol inside a sphere. Smooth (C^1), zero exactly when every sphere is inside
// the sampled surface. Adds its gradient to grad (when not null).
double containment_penalty(const std::vector<Eigen::Vector3d>& surface, double tol, double r_eq, const double* x,
                           std::size_t dim, double* grad);

// P = sum_{i<j} max(0, r_i + r_j - |c_i - c_j|)^2 / r_eq^2: zero exactly when no two spheres
// overlap. Adds its gradient to grad (when not null).
double overlap_penalty(double r_eq, const double* x, std::size_t dim, double* grad);

// Moves c inward until a ball of radius r_min at c sticks out by at most tol (signed distance
// sd(c) >= r_min - tol): steps along the distance gradient, else the nearest candidate centre
// that holds r_min. Returns whether c moved.
bool move_inward(const MeshOracle& oracle, const std::vector<Candidate>& candidates, double r_min, double tol,
                 Eigen::Vector3d& c);

// Shrinks radii so that no two spheres overlap: each overlapping pair scaled by
// |c_i - c_j| / (r_i + r_j). One pass suffices, since shrinking never makes a new overlap.
void shrink_apart(std::vector<Sphere>& spheres);

// Grows each sphere in turn until it touches a neighbour or reaches room(i) (the mesh, or the
// radius bound): the gaps the penalty leaves closed, so touching pairs can be bonded.
void grow_to_touch(std::vector<Sphere>& spheres, const std::vector<double>& room);

// The largest overlap r_i + r_j - |c_i - c_j| of any two spheres (<= 0: none overlap).
double largest_overlap(const std::vector<Sphere>& spheres);

}  // namespace clumpkit::shape::fit
