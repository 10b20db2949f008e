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
  // Hold the cell where it is (relax --strain): the grains minimise W_el alone and the
  // stress criterion is left out.
  bool fixed_cell = false;

  // The fields (model/option_fields.hpp); pressure and the hooks come from the caller.
  template <class Self, class Visit>
  static void for_each_field(Self& o, Visit&& visit) {
    visit(FieldInfo("minimizer_tol", "Force and stress target of the minimisers (relax and cycle "
                                     "set it to --newton-tol)")
              .in(open_range(0.0, 1.0)).programmatic(),
          o.tol_force);
    visit(FieldInfo("max_seconds", "lbfgs/fire: wall-time budget, s (0: none)")
              .in(at_least(0.0)).grouped(kMinimizerTuning).not_recorded(),
          o.max_seconds);
    visit(FieldInfo("minimizer_max_iterations", "Iteration budget (L-BFGS evaluations, FIRE steps)")
              .in(closed_range(1.0, 1e12)).programmatic(), o.max_iterations);
    visit(FieldInfo("lbfgs_memory", "L-BFGS: stored correction pairs")
              .in(closed_range(1.0, 1000.0)).programmatic(), o.lbfgs_memory);
    visit(FieldInfo("fire_dt_start", "FIRE: initial time step, in sqrt(m / K_N)")
              .in(open_closed_range(0.0, 10.0)).programmatic(), o.fire_dt_start);
    visit(FieldInfo("fire_dt_max", "FIRE: largest time step (>= fire_dt_start)")
              .in(open_closed_range(0.0, 100.0)).programmatic(), o.fire_dt_max);
    visit(FieldInfo("fire_dt_min", "FIRE: smallest time step (<= fire_dt_start)")
              .in(open_closed_range(0.0, 10.0)).programmatic(), o.fire_dt_min);
    visit(FieldInfo("fire_delay", "FIRE: N_delay").in(closed_range(0.0, 1e6)).programmatic(),
          o.fire_delay);
    visit(FieldInfo("fire_inc", "FIRE: f_inc").in(open_closed_range(1.0, 2.0)).programmatic(),
          o.fire_inc);
    visit(FieldInfo("fire_dec", "FIRE: f_dec").in(open_range(0.0, 1.0)).programmatic(), o.fire_dec);
    visit(FieldInfo("fire_alpha", "FIRE: alpha_start").in(open_range(0.0, 1.0)).programmatic(),
          o.fire_alpha);
    visit(FieldInfo("fire_alpha_dec", "FIRE: f_alpha").in(open_range(0.0, 1.0)).programmatic(),
          o.fire_alpha_dec);
    visit(FieldInfo("fire_max_uphill", "FIRE: N_P<0 max").in(closed_range(1.0, 1e12)).programmatic(),
          o.fire_max_uphill);
    visit(FieldInfo("minimizer_skin", "Neighbour-search skin, in mean diameters")
              .in(open_closed_range(0.0, 1.0)).programmatic(), o.skin);
    visit(FieldInfo("minimizer_fixed_cell", "Hold the cell (relax --strain sets it)")
              .programmatic().not_recorded(),
          o.fixed_cell);
  }
  void validate() const;  // throws InputError
};

// SolveCost: iterations (FIRE steps / L-BFGS evaluations of H and its gradient),
// wall_seconds.
struct MinimizeSummary : SolveCost {
  Termination termination = Termination::NoConvergence;
  std::string message;
  EquilibriumReport residual;  // of the final state (static forces)
  bool equilibrium() const { return termination == Termination::Converged; }
};

}  // namespace granpack
