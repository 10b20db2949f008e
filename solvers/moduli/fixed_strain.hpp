#pragma once
// Equilibrium of the grains in a fixed, strained cell: the cell lengths and every grain
// taken affinely by L_a -> (1 + e_a) L_a (the strain of `relax --strain`, and the finite
// differences of the moduli), then the grains relaxed by Newton on the grain block of the
// network stiffness K~ (NetworkModel) with the cell strains left out of the unknowns.
// The history is frozen at the input state (one increment); the unknowns are those of the
// moduli (elastic_moduli.hpp: backbone, rattlers freed, one grain pinned).
#include <Eigen/Core>

#include "model/packing.hpp"
#include "model/vec.hpp"

namespace granpack {

struct FixedStrainOptions {
  Vec3 strain = Vec3::Zero();  // e_a, relative change of the cell lengths. |e_a| < 0.1.
  // Every force component < tol_force P a^2 (P the state's pressure) or 10x the round-off
  // floor, whichever is larger. Range (0, 1).
  double tol_force = 1e-12;
  int max_iterations = 50;  // Newton iterations. Range [1, 1e6].
  // Statuses: false, return mapping at every evaluation (the friction law); true, every
  // contact sticks (the elastic response of the moduli's `stick`).
  bool stick = false;
  double skin = 0.1;  // neighbour-search skin, mean diameters. Range (0, 1).
  void validate() const;
};

struct FixedStrainSummary {
  bool converged = false;
  int iterations = 0;
  double residual = 0.0;  // largest force component over the grain unknowns, P a^2
  // Cauchy stress sigma of the final state (Voigt xx yy zz yz xz xy, compressive positive,
  // eq. (5) static), Pa, from the relaxing model itself: with `stick` a contact may end
  // beyond the Coulomb cone (|T| > mu N, the elastic response the moduli's `stick`
  // linearises), and the written state, read back, would have it projected onto the cone.
  Eigen::Matrix<double, 6, 1> stress = Eigen::Matrix<double, 6, 1>::Zero();
};

// Moves `packing` (history written, velocities zero) to the equilibrium at the strained
// cell. P a^2 uses packing.pressure (> 0 required).
FixedStrainSummary relax_fixed_strain(Packing& packing, const FixedStrainOptions& options);

}  // namespace granpack
