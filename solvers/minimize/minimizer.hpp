#pragma once
// Frictionless equilibrium at pressure P as the minimum of the enthalpy H = W_el + P Omega
// (enthalpy.hpp), by L-BFGS (NLopt's LD_LBFGS) or FIRE 2.0. mu must be 0 (InputError
// otherwise: with friction there is no potential). Both leave the packing in its last
// state with velocities zero and the contact history written (normals and overlaps).
#include "common/solve_target.hpp"
#include "minimize/minimize_options.hpp"
#include "model/packing.hpp"

namespace granpack {

enum class MinimizerKind { Lbfgs, Fire };

bool have_nlopt();

// Minimises H at target.pressure. The interrupt hook is checked, and on_iteration called
// (source lbfgs or fire: evaluations or steps, the force residual), every
// options.progress_seconds. Throws InputError when mu > 0, the options or the target are
// invalid, or L-BFGS is asked for without NLopt.
MinimizeSummary minimize_enthalpy(Packing& packing, const MinimizeOptions& options,
                                  MinimizerKind kind, const SolveTarget& target);

}  // namespace granpack
