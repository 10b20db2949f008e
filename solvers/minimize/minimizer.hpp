#pragma once
// Frictionless equilibrium at pressure P as the minimum of the enthalpy H = W_el + P Omega
// (enthalpy.hpp), by L-BFGS (NLopt's LD_LBFGS) or FIRE 2.0. mu must be 0 (InputError
// otherwise: with friction there is no potential). Both leave the packing in its last
// state with velocities zero and the contact history written (normals and overlaps).
#include "minimize/minimize_options.hpp"
#include "model/packing.hpp"

namespace granpack {

enum class MinimizerKind { Lbfgs, Fire };

bool have_nlopt();

// Throws InputError when mu > 0, the options are invalid, or L-BFGS is asked for without
// NLopt.
MinimizeSummary minimize_enthalpy(Packing& packing, const MinimizeOptions& options,
                                  MinimizerKind kind);

}  // namespace granpack
