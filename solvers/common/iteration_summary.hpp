#pragma once
// What a solver hands to SolveTarget::on_iteration after each iterate (STYLE.md 15, after
// Ceres's IterationSummary): the residuals of the paper's criteria at the iterate, the step
// that led to it, the contact network, and the cost so far. Solvers fill it; they build no
// text (tools/cli/progress.cpp formats it).
//   dem     every DemOptions::progress_seconds of wall time (a step is an iteration)
//   newton  at every iterate of every increment, the converged one included
//   lbfgs   every MinimizeOptions::progress_seconds (an evaluation is an iteration)
//   fire    the same (a FIRE step is an iteration)
#include <string>

#include "analysis/equilibrium.hpp"
#include "common/solve_cost.hpp"

namespace granpack {

enum class IterationSource { Dem, Newton, Lbfgs, Fire };
std::string to_string(IterationSource s);

// The grain with the largest residual component (Newton): a stall on a grain with few
// contacts, all sliding, is a soft mode (its slip has no stiffness), one on a well-held
// grain is not (docs/solvers.md, "Known limits").
struct WorstGrain {
  int grain = -1;         // -1: none
  double residual = 0.0;  // largest component, N (force) or N m (moment)
  int contacts = 0;       // touching contacts of the grain
  int sliding = 0;        // of them, on the slip branch
  bool unknown = false;   // an active grain (false: a rattler, or pinned out)
};

// The SolveCost is the cost so far (the run's totals at this iterate): newton fills
// factorizations, krylov_iterations and wall_seconds.
struct IterationSummary : SolveCost {
  IterationSource source = IterationSource::Newton;
  long iteration = 0;  // within the increment (Newton), else since the run's start
  // Residuals at the iterate (velocities zero for the quasistatic solvers): forces in
  // P a^2, moments in P a^3, relative stress error, kinetic energy per grain in P a^3.
  EquilibriumReport residual;

  // dem: simulated time (sqrt(m/(aP))), mean stress tr(sigma)/3 (Pa), Phi, z.
  double time = 0.0;
  double mean_stress = 0.0;
  double solid_fraction = 0.0;
  double coordination = 0.0;

  // newton: the increment (1-based) of how many, and the contact network at the iterate.
  int increment = 0;
  int increments = 0;
  int contacts = 0;  // touching pairs
  int sliding = 0;   // of them, on the slip branch
  int rattlers = 0;  // grains outside the backbone (no unknowns)
  int dofs = 0;      // unknowns
  // mu > 0: min |T_tr| / (mu N) of the sliding contacts, max of the sticking ones.
  double slip_margin_min = 0.0;
  double stick_margin_max = 0.0;
  WorstGrain worst_force, worst_moment;

  // newton: the step that led to this iterate (step_taken false at an increment's first
  // iterate and after a status update).
  bool step_taken = false;
  double step_length = 0.0;      // line-search step t, in units of the Newton step
  double step_cap = 0.0;         // the step bound's t (trust region), before backtracking
  bool rotation_bounded = false; // the cap was set by a rotation (NewtonOptions::rotation_step_bound)
  double shift = 0.0;            // Levenberg-Marquardt shift, relative to mean |diag K~|
  double linear_residual = 0.0;  // |K~ dq~ - f~| / |f~| of the step
  double forcing_term = 0.0;     // the GMRES tolerance eta of the step (mu > 0)
  long step_krylov_iterations = 0;
  long step_factorizations = 0;

  long residual_evaluations = 0;  // newton: so far
};

}  // namespace granpack
