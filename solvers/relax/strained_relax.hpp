#pragma once
// relax --strain: the cell strained by L_a -> (1 + e_a) L_a and held there while the grains
// relax, with any back-end of relax() (issue 25: the finite-difference check of the moduli
// and a deviatoric loading path, e.g. the pure shear (e, -e, 0) at a fixed cell).
//   newton: the affine jump, then Newton on the grains (moduli/fixed_strain.hpp; friction
//           incremental from the input's history, return mapping, or every contact stuck);
//   dem:    the cell driven to the strained lengths at |eps_dot| within the inertia bound
//           (the contacts' history follows the affine motion), then held
//           (CellControl::Strain), until the force, moment and energy criteria hold;
//   auto:   dem to the auto options' switch tolerances, then newton at the reached cell;
//   lbfgs, fire (mu = 0): the affine jump, then W_el minimised at the fixed cell.
// The stress criterion is left out everywhere: the stress is what the strain gives. The
// target pressure only sets the units of the criteria (P a^2, P a^3) and of the DEM time.
#include <Eigen/Core>

#include "moduli/fixed_strain.hpp"
#include "relax/relaxer.hpp"

namespace granpack {

struct StrainedRelaxResult {
  RelaxSummary summary;  // termination Converged when force, moment and energy criteria hold
  // Cauchy stress of the final state, Voigt xx yy zz yz xz xy, compressive positive, Pa
  // (newton: its own model's, see FixedStrainSummary::stress; else eq. (5) of the state).
  Eigen::Matrix<double, 6, 1> stress = Eigen::Matrix<double, 6, 1>::Zero();
};

// Throws InputError for invalid options, strain.stick with another back-end than newton
// (only Newton's fixed statuses can hold every contact on the stick branch), and lbfgs or
// fire with mu > 0.
StrainedRelaxResult relax_strained(Packing& packing, const RelaxOptions& options,
                                   const FixedStrainOptions& strain);

}  // namespace granpack
