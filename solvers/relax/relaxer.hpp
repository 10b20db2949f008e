#pragma once
// One switch in front of every way to bring a packing to equilibrium at pressure P
// (STYLE.md 7): the CLI (relax, cycle) and the protocols call relax(), never a back-end.
//   dem     damped dynamics with the stress-controlled cell (solvers/dem)
//   newton  sparse Newton on the contact network, incremental friction (solvers/newton)
//   auto    DEM until the network is settled, then Newton; back to DEM if Newton fails
//   lbfgs   enthalpy minimisation, mu = 0 only (solvers/minimize, NLopt)
//   fire    the same with FIRE 2.0
#include <limits>
#include <string>

#include "common/solve_target.hpp"
#include "dem/dem_options.hpp"
#include "minimize/minimize_options.hpp"
#include "model/packing.hpp"
#include "newton/newton_solver.hpp"

namespace granpack {

enum class SolverKind { Dem, Newton, Auto, Lbfgs, Fire };
SolverKind solver_kind_from_string(const std::string& s);  // throws InputError
std::string to_string(SolverKind k);

// --solver auto: DEM until the network is settled, then Newton.
// Switch criterion: the DEM run stops when its force, moment and stress residuals are
// below switch_tol_force (P a^2, P a^3, relative) and its kinetic energy per grain below
// switch_tol_energy P a^3: the contact network then changes little, and Newton's
// contact-set updates take care of the rest. If Newton fails (no convergence, lost
// rigidity), the state before Newton is restored, DEM continues with both switch
// tolerances divided by retry_factor (never below the user's criteria), and Newton tries
// again, at most max_attempts times, and not again from a DEM state at the user's force
// and energy criteria (a second attempt from it would repeat the first); after that DEM
// alone finishes with the user's criteria.
// mu = 0: between DEM and Newton, an enthalpy minimiser (solvers/minimize) finishes the
// rearrangement to minimizer_tol: after a pressure step a frictionless network keeps
// negative curvature (Newton declines: "not settled") long after DEM's residual is below
// 1e-2. L-BFGS first (NLopt; it crosses that stretch 5-7x faster than DEM and stops near
// 1e-5, where H's round-off ends it), FIRE when L-BFGS ends above 1e-4 or is not built
// in (docs/performance.md). minimizer_tol = 0 skips the stage; a Newton target looser
// than minimizer_tol is the minimiser's target instead.
struct AutoOptions {
  double switch_tol_force = 1e-2;   // range (0, 1)
  double switch_tol_energy = 1e-5;  // range (0, 1)
  double retry_factor = 10.0;       // range (1, 1e6]
  int max_attempts = 3;             // range [1, 100]
  // Newton iterations per increment allowed to every attempt but the last
  // (NewtonOptions::max_iterations caps the last; after DEM an attempt is one increment).
  // Over the A and D cycles at n = 1000 and the A cycle at n = 4000 (mu = 0.3, 2026-12-18)
  // none of the 50 attempts that converged needed more than 19 iterations, and the five
  // that ran past 20 all failed after 25-60 iterations (up to 12 factorisations at
  // n = 4000) where DEM then did the creep (docs/solvers.md). Range [1, 1e6].
  int attempt_iterations = 20;
  double minimizer_tol = 1e-6;      // mu = 0: minimiser to this force residual; [0, 1)
  double minimizer_seconds = 0.0;        // its wall-time budget, s (0: none)
  // mu = 0: first L-BFGS straight from the input state (no DEM), then FIRE to
  // minimizer_tol, then Newton; the DEM path below only if that falls short. From the
  // state before a sqrt(10) step at n = 4000, L-BFGS reaches 1e-4 in 5 700 evaluations
  // where from DEM's 1e-2 state it needed 90 000, and FIRE then takes its stall at ~5e-5
  // to 1e-6 in 1 300 (docs/performance.md). false: DEM first, as before.
  bool minimizer_first = true;

  template <class Self, class Visit>
  static void for_each_field(Self& o, Visit&& visit) {
    const char* g = kAutoStrategy;
    visit(FieldInfo("switch_tol", "auto: DEM runs until force, moment and stress residuals are "
                                  "below this, then Newton takes over")
              .in(open_range(0.0, 1.0)).grouped(g),
          o.switch_tol_force);
    visit(FieldInfo("switch_tol_energy", "auto: and the kinetic energy per grain is below this, "
                                         "in P a^3")
              .in(open_range(0.0, 1.0)).grouped(g),
          o.switch_tol_energy);
    visit(FieldInfo("auto_attempt_iterations", "auto: Newton iterations per increment allowed to "
                                               "each attempt but the last; one that needs more "
                                               "hands back to DEM")
              .in(closed_range(1.0, 1e6)).grouped(g),
          o.attempt_iterations);
    visit(FieldInfo("auto_minimizer_tol", "auto, mu = 0: L-BFGS (FIRE if it fails) finishes the "
                                          "rearrangement to this force residual before Newton "
                                          "(0: straight from DEM to Newton)")
              .in(closed_open_range(0.0, 1.0)).grouped(g),
          o.minimizer_tol);
    visit(FieldInfo("auto_dem_first", "auto, mu = 0: start with DEM to --switch-tol as with "
                                      "friction, instead of L-BFGS from the input state (for "
                                      "comparison)")
              .grouped(g).flag_sets_false(),
          o.minimizer_first);
    visit(FieldInfo("auto_retry_factor", "auto: after a failed Newton attempt DEM goes on to "
                                         "switch tolerances this much tighter")
              .in(open_closed_range(1.0, 1e6)).programmatic(),
          o.retry_factor);
    visit(FieldInfo("auto_max_attempts", "auto: Newton attempts before DEM alone finishes")
              .in(closed_range(1.0, 100.0)).programmatic(),
          o.max_attempts);
    visit(FieldInfo("auto_minimizer_seconds", "auto, mu = 0: the minimisers' wall-time budget, s "
                                              "(0: none)")
              .in(at_least(0.0)).programmatic().not_recorded(),
          o.minimizer_seconds);
  }
  void validate() const;  // throws InputError
};

struct RelaxOptions {
  SolverKind solver = SolverKind::Dem;
  // Where every back-end goes: pressure, the user's criteria, the interrupt hook and the
  // per-iteration callback (solvers/common/solve_target.hpp).
  SolveTarget target;
  // DEM back-end: inertia bound, step budget, DemProgress and checkpoint hooks (its own
  // pressure, criteria and interrupted are replaced by the target's).
  DemOptions dem;
  // Newton back-end. Its tol_force (default 1e-10) is how far Newton goes; the result is
  // Converged when the user's criteria (target.criteria) hold too.
  NewtonOptions newton;
  AutoOptions automatic;
  // Minimisers, mu = 0 only.
  MinimizeOptions minimize;

  // The back-end switch; dem, newton, automatic and minimize have their lists.
  template <class Self, class Visit>
  static void for_each_field(Self& o, Visit&& visit) {
    visit(FieldInfo("solver", "Back-end: dem, newton, auto (DEM to --switch-tol, for mu = 0 then "
                              "L-BFGS/FIRE to --auto-minimizer-tol, then Newton; back to DEM if "
                              "Newton fails), lbfgs or fire (mu = 0 only)"),
          choice(o.solver, {"dem", "newton", "auto", "lbfgs", "fire"}, to_string,
                 solver_kind_from_string));
  }
  void validate() const;
};

// SolveCost: every count of the back-ends that ran; wall_seconds the whole relaxation.
struct RelaxSummary : SolveCost {
  SolverKind solver = SolverKind::Dem;
  Termination termination = Termination::NoConvergence;
  std::string message;
  EquilibriumReport residual;  // of the final state
  long dem_rebuilds = 0;            // Verlet-list rebuilds of the DEM
  double dem_simulated_time = 0.0;  // DEM's simulated time, in sqrt(m/(aP)) (DemSummary)
  long minimizer_steps = 0;  // auto, mu = 0: L-BFGS evaluations + FIRE steps before Newton
  long stagnated_solves = 0;   // GMRES solves accepted short of their tolerance (NewtonSummary)
  // auto: the DEM tolerance (force, P a^2) of the state from which the Newton attempt
  // that ended the run started (the switch tolerance when the minimisers' path, mu = 0,
  // ended it); 0 when none did (DEM finished).
  double newton_switch_tol = 0.0;
  // The least DemSummary::min_stress_ratio of the DEM stages; NaN when no DEM ran.
  double min_stress_ratio = std::numeric_limits<double>::quiet_NaN();
  // Where the time went: DEM, Newton (within it: stiffness assembly, linear solves,
  // factorisations), s.
  double dem_seconds = 0.0;
  double newton_seconds = 0.0;
  double assembly_seconds = 0.0;
  double linear_seconds = 0.0;
  double factorization_seconds = 0.0;
  bool equilibrium() const { return termination == Termination::Converged; }
};

// Moves `packing` to equilibrium at options.target.pressure with the chosen back-end. The
// packing is left in its last state whatever the outcome.
RelaxSummary relax(Packing& packing, const RelaxOptions& options);

}  // namespace granpack
