#pragma once
// The seed material a clump's Rayleigh time step is stated for, and the seed's default G and nu
// (the starting set of dem-force-laws.md) wherever a seed's stiffness has a default.

namespace clumpkit::shape {

struct TimeStepMaterial {
  double shear_modulus = 1e7;  // Pa (reference starting set, dem-force-laws.md)
  double poisson_ratio = 0.3;
};

}  // namespace clumpkit::shape
