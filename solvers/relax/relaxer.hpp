#pragma once
// One switch in front of every way to bring a packing to equilibrium at pressure P
// (STYLE.md 7): the CLI (relax, cycle) and the protocols call relax(), never a back-end.
//   dem     damped dynamics with the stress-controlled cell (solvers/dem)
//   newton  sparse Newton on the contact network, incremental friction (solvers/newton)
//   auto    DEM until the network is settled, then Newton; back to DEM if Newton fails
//   lbfgs   enthalpy minimisation, mu = 0 only (solvers/minimize, NLopt)
//   fire    the same with FIRE 2.0
#include <string>

#include "dem/dem_options.hpp"
#include "model/packing.hpp"

namespace granpack {

enum class SolverKind { Dem, Newton, Auto, Lbfgs, Fire };
SolverKind solver_kind_from_string(const std::string& s);  // throws InputError
std::string to_string(SolverKind k);

struct RelaxOptions {
  SolverKind solver = SolverKind::Dem;
  // pressure, criteria, inertia bound, step budget, progress and interrupt hooks; the
  // quasistatic back-ends read pressure, criteria, progress and interrupted from here.
  DemOptions dem;
  void validate() const;
};

struct RelaxSummary {
  SolverKind solver = SolverKind::Dem;
  Termination termination = Termination::NoConvergence;
  std::string message;
  EquilibriumReport residual;  // of the final state
  long dem_steps = 0;
  long iterations = 0;       // Newton / minimiser iterations
  long factorizations = 0;   // sparse factorizations
  double wall_seconds = 0.0;
  bool equilibrium() const { return termination == Termination::Converged; }
};

// Moves `packing` to equilibrium at options.dem.pressure with the chosen back-end. The
// packing is left in its last state whatever the outcome.
RelaxSummary relax(Packing& packing, const RelaxOptions& options);

}  // namespace granpack
