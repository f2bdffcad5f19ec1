#pragma once
// The smooth fitting objective and its analytic gradient (see fit_clump.hpp for the formula).
#include <Eigen/Dense>

#include <vector>

namespace clumpkit::shape::fit {

struct ObjectiveData {
  std::vector<Eigen::Vector3d> points;  // stratified volume samples
  std::vector<double> label;            // 1 inside the mesh, 0 outside
  double cell_volume = 0;               // volume each sample stands for
  double target_volume = 0;             // sum of label * cell_volume
  std::vector<Eigen::Vector3d> surface; // samples on the mesh surface
  double r_eq = 0;
  Eigen::Vector3d ref_centre;           // mesh centroid: second moments are taken about it
  Eigen::Matrix3d target_gyration;      // I_T / V_T from the same samples
  double waviness_weight = 0, inertia_weight = 0;
  // Uniform grid over the samples, which are stored cell by cell: cell_of[k] is sample k's cell.
  Eigen::Vector3d grid_origin;
  double grid_cell = 0;
  Eigen::Vector3i grid_dims;
  std::vector<int> cell_of;
};

// Reorders the samples cell by cell (stable) and fills the grid fields.
void build_sample_grid(ObjectiveData& data, double cell);

struct ObjectiveTerms {
  double volume = 0, waviness = 0, inertia = 0;
  double total() const { return volume + waviness + inertia; }
};

// x = [c_x, c_y, c_z, r] per sphere; grad (same size) may be null.
ObjectiveTerms evaluate_objective(const ObjectiveData& data, double eps, const std::vector<double>& x, double* grad);

}  // namespace clumpkit::shape::fit
