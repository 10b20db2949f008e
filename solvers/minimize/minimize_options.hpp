#pragma once
// Options and Summary of the enthalpy minimisers (mu = 0): L-BFGS (NLopt) and FIRE 2.0.
// For mu = 0 the equilibrium at pressure P minimises H = W_el + P Omega (Hertz:
// W_el = sum_c (2/5) N_c h_c); the unknowns are the grain positions and the three cell
// lengths (enthalpy.hpp).
#include <string>

#include "analysis/equilibrium.hpp"
#include "common/termination.hpp"

namespace granpack {

// How the minimisers get there; the target pressure, interrupt hook and progress callback
// are the SolveTarget given to minimize_enthalpy().
struct MinimizeOptions {
  // Stops when every force component < tol_force P a^2 and |sigma_aa - P|/P < tol_force.
  // Range (0, 1).
  double tol_force = 1e-10;
  // Iteration budget (L-BFGS: function evaluations; FIRE: steps). Range [1, 1e12].
  long max_iterations = 2'000'000;
  // Wall-time budget, s (0: none). Range [0, inf).
  double max_seconds = 0.0;
  // L-BFGS: number of stored correction pairs. Range [1, 1000].
  int lbfgs_memory = 10;
  // FIRE 2.0 (Guenole et al. 2020, Comput. Mater. Sci. 175, 109584, table 1 defaults):
  // initial and maximum time steps as fractions of sqrt(m / K_N) at the mean overlap.
  double fire_dt_start = 0.1;   // range (0, 10]
  double fire_dt_max = 1.0;     // range (0, 100], >= fire_dt_start
  double fire_dt_min = 0.002;   // range (0, fire_dt_start]
  int fire_delay = 20;          // N_delay, range [0, 1e6]
  double fire_inc = 1.1;        // f_inc, range (1, 2]
  double fire_dec = 0.5;        // f_dec, range (0, 1)
  double fire_alpha = 0.25;     // alpha_start, range (0, 1)
  double fire_alpha_dec = 0.99; // f_alpha, range (0, 1)
  long fire_max_uphill = 2000;  // N_P<0 max, range [1, 1e12]
  // Neighbour-search skin, in mean diameters. Range (0, 1].
  double skin = 0.1;
  // Wall time between progress reports (SolveTarget::on_iteration) and interrupt checks, s.
  double progress_seconds = 2.0;

  void validate() const;  // throws InputError
};

struct MinimizeSummary {
  Termination termination = Termination::NoConvergence;
  std::string message;
  long iterations = 0;   // FIRE steps / L-BFGS evaluations of H and its gradient
  double wall_seconds = 0.0;
  EquilibriumReport residual;  // of the final state (static forces)
  bool equilibrium() const { return termination == Termination::Converged; }
};

}  // namespace granpack
