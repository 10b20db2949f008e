#pragma once
// The pieces relax() and the auto strategy share (private to solvers/relax): one stage of
// a back-end run towards the options' target, and how its summary adds to relax's.
#include <algorithm>
#include <string>

#include "dem/dem_options.hpp"
#include "minimize/minimizer.hpp"
#include "model/errors.hpp"
#include "relax/relaxer.hpp"

namespace granpack {

// The DEM options of a relax run towards its target (dem_solver.hpp, towards()).
DemOptions dem_options(const RelaxOptions& o);

// A back-end's summary added to relax's: costs summed, the residual and termination the
// stage's (a Newton run stalled at round-off counts as Converged; judge() decides).
void add(RelaxSummary& r, const DemSummary& s);
void add(RelaxSummary& r, const NewtonSummary& s);

// The user's criteria on a quasistatic result (no velocities: kinetic energy 0): a
// Converged termination that misses them becomes NoConvergence.
void judge(RelaxSummary& r, const EquilibriumCriteria& c);

// v to 2 significant digits, for the auto strategy's account of its stages.
inline std::string sci(double v) { return format_number(v, 2); }

// max(force residual, stress error) of a result.
inline double worst_residual(const EquilibriumReport& r) {
  return std::max(r.max_force_residual, r.stress_error);
}

// --solver auto (auto_strategy.cpp): fills r (its message without the "auto: " prefix).
void run_auto_strategy(Packing& packing, const RelaxOptions& o, RelaxSummary& r);

}  // namespace granpack
