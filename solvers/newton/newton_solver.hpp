#pragma once
// Quasistatic equilibrium at pressure P by Newton's method on the contact network
// (network_model.hpp): tight equilibria (residuals 1e-10 and below) that DEM approaches
// only slowly.
//
// Procedure:
//   - the change from the state's current mean stress P0 to P is split into increments
//     (geometric in P, `increments_per_decade`; one when P0 ~ P). Each increment starts
//     with an affine predictor (the strain that scales the mean overlap as P^(2/3)), then
//     Newton iterations with the stick/slip statuses fixed; statuses are then updated by
//     return mapping and the increment continued until they are consistent (mu > 0);
//   - rattlers: grains outside the backbone (find_backbone, every touching contact
//     counted, or those above backbone_threshold <N>) are no unknowns; they are moved just
//     out of contact (they carry no force, Phi and the backbone are unchanged); the
//     backbone is recomputed whenever the contact set changes (contacts open and close
//     during the iterations);
//   - rigid-body modes: the translations are removed by fixing the displacement of one
//     backbone grain (the net internal force vanishes identically, so its balance
//     follows from the others'); the cell has no rotation (diagonal cell);
//   - every step is bounded (|y| <= mean overlap, |a theta| <= rotation_step_bound x
//     mean overlap) and guarded by a backtracking (Armijo) line search on |f~|^2 / 2;
//   - a failed factorisation (singular, or indefinite for CHOLMOD) is retried with a
//     Levenberg-Marquardt shift; when no shift gives a descent step the network has lost
//     rigidity: Termination::NumericalFailure with `lost_rigidity` set, and the caller
//     (relax, --solver auto) hands back to DEM.
#include <string>

#include "common/solve_target.hpp"
#include "common/termination.hpp"
#include "model/option_fields.hpp"
#include "model/packing.hpp"
#include "quasistatic/preconditioner_matrix.hpp"
#include "quasistatic/sparse_solver.hpp"

namespace granpack {

// How Newton gets there; where to (pressure, criteria, interrupt, the per-iteration
// callback) is the SolveTarget given to run().
struct NewtonOptions {
  // Convergence: every force component < tol_force P a^2, every moment component
  // < tol_force P a^3, |sigma_aa - P|/P < tol_force. Range (0, 1).
  double tol_force = 1e-10;
  // Newton iterations per increment (all status passes together): a Newton run that has
  // not converged after this many will not (auto then hands back to DEM). Range [1, 1e6].
  int max_iterations = 60;
  // "Not settled": gives up after this many iterations of an increment if the force
  // residual has not fallen below `settle_ratio` times its value at the increment's
  // start (the network is still rearranging: a job for DEM or FIRE, and `auto` hands back
  // at once instead of paying for max_iterations). Ranges [1, 1e6], (0, 1].
  int settle_iterations = 8;
  // Gives up when the force residual has not been halved for this many iterations in a
  // row (a stall far from the round-off floor: `auto` then relaxes further by DEM).
  int stall_iterations = 12;
  double settle_ratio = 1.0;
  // Not settled at once, from the second iteration on, when the force residual exceeds
  // this times its value at the increment's start: the steps lead away into a
  // rearrangement (D, n = 4000, 31.6 kPa from DEM's 1e-2 state: 0.009 -> 0.085 -> 0.20,
  // and 8 iterations, 40 s, before settle_iterations ended it). The start residual is
  // taken at least as the target tolerance and 100x the round-off floor, so that a start
  // with forces already converged (moments or stress not yet) cannot trip it. Range
  // (1, inf); 0: never.
  double divergence_ratio = 10.0;
  // mu > 0: the step bound on rotations, |a theta| <= rotation_step_bound x the mean
  // overlap (translations: |y| <= the mean overlap). A grain whose contacts all slide has
  // a rotation mode of almost no stiffness (a rotation changes no overlap, and a sliding
  // contact resists nothing along its slip), whose Newton step is large and harmless:
  // bounded like a translation, it cut the whole step to 0.023 on A at 10 -> 31.6 MPa
  // (n = 4000; 7 iterations instead of 5). 100, replayed level by level on nine A and D
  // cycles: 4-27 % fewer Newton iterations on eight, as many levels at 1e-10 in all
  // (docs/performance.md, 2026-12-20, third session). Range [1, inf).
  double rotation_step_bound = 100.0;
  // mu = 0: iterate with shifted (modified-Newton) steps even when the stiffness at the
  // start has negative curvature, instead of declining at once (not_settled).
  bool allow_unsettled_start = false;
  // mu > 0: true keeps the stick/slip (and K_T scaling) statuses fixed while Newton
  // iterates and updates them by return mapping between passes (smooth residual per pass,
  // the scheme of the design card); false does the return mapping at every evaluation
  // (semi-smooth Newton: the residual stays continuous when loaded contacts open, which
  // the fixed-status residual is not). Default false: more robust on real packings.
  bool fixed_statuses = false;
  // Return-mapping passes per increment (mu > 0, fixed_statuses). Range [1, 1e6].
  int max_status_passes = 50;
  // Pressure increments per decade of |log10(P/P0)|. Range (0, 1000].
  double increments_per_decade = 4.0;
  // Backtracking halvings per line search. Range [0, 60].
  int max_backtracks = 30;
  // Armijo constant c in |f(q + t d)|^2 <= (1 - 2 c t) |f(q)|^2. Range (0, 0.5).
  double armijo = 1e-4;
  // Neighbour-search skin, in mean diameters. Range (0, 1].
  double skin = 0.1;
  // Back-end of the linear solves (sparse_solver.hpp).
  LinearSolverKind linear_solver = LinearSolverKind::Auto;
  // mu > 0 (GMRES): inexact Newton with Eisenstat-Walker forcing terms (choice 2,
  // gamma = 0.9, alpha = 2, eta in [1e-10, 1e-3]): GMRES solves to |f - K dq| <= eta |f|
  // with eta ~ (|f_k| / |f_k-1|)^2, loose while the residual is large, tight near the
  // solution (superlinear convergence kept). false: eta = 1e-10 for every solve.
  bool inexact = true;
  // mu > 0 (GMRES): try the previous solve's preconditioner factor first (one restart
  // cycle) and factorise only when it does not converge. false: a fresh factor per solve.
  bool reuse_factors = true;
  // mu > 0 (GMRES): a solve with a reused factor that needs more GMRES iterations than
  // this marks the factor stale, and the next solve factorises afresh (0: never). A
  // factor made before contacts start sliding stays "good enough" (it converges within
  // its restart cycle) while costing 2-3x the iterations of a fresh one; a float
  // factorisation costs ~40 GMRES iterations at n = 4000. A at 10 MPa, n = 4000: 7 Newton
  // iterations instead of 9, 86 GMRES iterations instead of 218, 2 factorisations
  // instead of 1, 10-15 % less time; the unloading levels of the A cycle relaxed alone
  // from the same states take the same time, whole cycles within the box's noise
  // (docs/solvers.md). Range [0, 1e6].
  int refresh_krylov_iterations = 20;
  // mu > 0 (GMRES): the matrix whose symmetric part the preconditioner factorises
  // (preconditioner_matrix.hpp). SlipFree (K~ without the sliding contacts' mu K_N t^ n^T)
  // made 37-51 % fewer factorisations over whole A and D cycles than Stiffness (sym(K~),
  // indefinite where contacts slide; docs/performance.md, 2026-12-18).
  PreconditionerMatrix preconditioner = PreconditionerMatrix::SlipFree;
  // mu > 0 (GMRES): factorise and apply the preconditioner in single precision
  // (single_precision_factor.hpp): the factorisation takes half of CHOLMOD's double time
  // and the two triangular solves per Krylov iteration read half the memory. false:
  // CHOLMOD's double factorisation and solves.
  bool single_precision_preconditioner = true;
  // Rattlers are moved this fraction of the mean overlap beyond contact. Range (0, 1].
  double rattler_margin = 0.01;
  // A grain the backbone count calls a rattler (too few contacts to be held) is freed only
  // if none of its contacts carries more than this fraction of the mean normal force:
  // far from equilibrium (a DEM state at 1e-2) a grain on three nearly coplanar contacts
  // can bear a full load, and freeing it threw ~5 P a^2 onto its neighbours (A0,
  // n = 4000). Such a grain stays an unknown. (That load came from the grains free_grain
  // could not move out of contact and left pushed into others; it now puts them back,
  // as unknowns: tests/test_newton.cpp.) Range [0, inf) (large: free them all).
  double rattler_load = 1e-2;
  // The backbone (hence the unknowns) counts a contact when its normal force exceeds this
  // fraction of the mean <N> (BackboneOptions::relative_threshold); grains below it on
  // every contact are rattlers, moved out of contact (a grain only the threshold's cascade
  // makes a rattler is freed only if it is as weak). 0 (the default) counts every touching
  // contact; the analyses' z* and x0 use 1e-4. With 1e-4 a grain wedged between two
  // neighbours, both contacts sliding at the Coulomb limit with N ~ 2.5e-5 <N>, is a
  // rattler: Newton had crawled on it for 60 iterations (A, n = 4000, 100 kPa on
  // unloading) and converges in 10. Over whole mu = 0.3 cycles (six D seeds at n = 1000,
  // A at 1000 and 4000) 1e-4 was no better than 0 once free_grain put back the grains it
  // cannot free (docs/performance.md, "Soft modes of the frictional Newton"). Range [0, 1).
  double backbone_threshold = 0.0;
  // The fields (model/option_fields.hpp); pressure and the hooks come from the caller.
  template <class Self, class Visit>
  static void for_each_field(Self& o, Visit&& visit) {
    const char* g = kNewtonTuning;
    visit(FieldInfo("newton_tol", "Newton/minimiser target: force < tol P a^2, moment < tol P a^3, "
                                  "|sigma_aa - P|/P < tol")
              .in(open_range(0.0, 1.0)).grouped(g),
          o.tol_force);
    visit(FieldInfo("linear_solver", "Sparse solver: auto (mu = 0: CHOLMOD; mu > 0: GMRES "
                                     "preconditioned by a CHOLMOD factor, UMFPACK if GMRES fails), "
                                     "cholmod, umfpack, eigen-ldlt, eigen-lu")
              .grouped(g),
          choice(o.linear_solver, {"auto", "cholmod", "umfpack", "eigen-ldlt", "eigen-lu"},
                 to_string, linear_solver_from_string));
    visit(FieldInfo("preconditioner", "mu > 0, --linear-solver auto: the matrix whose symmetric "
                                      "part CHOLMOD factorises for GMRES: slip-free (without the "
                                      "sliding contacts' mu K_N t n^T), sym (the stiffness) or "
                                      "completed (plus (mu/2)^2 K_N t t^T per sliding contact)")
              .grouped(g),
          choice(o.preconditioner, {"slip-free", "sym", "completed"}, to_string,
                 preconditioner_from_string));
    visit(FieldInfo("preconditioner_refresh", "mu > 0: a GMRES solve with the reused factor that "
                                              "needs more iterations makes the next one "
                                              "factorise afresh (0: never)")
              .in(closed_range(0.0, 1e6)).grouped(g),
          o.refresh_krylov_iterations);
    visit(FieldInfo("newton_divergence", "An attempt whose force residual exceeds this times its "
                                         "start value, from the 2nd iteration, is not settled "
                                         "(auto hands back to DEM); 0: never")
              .in(zero_or(above(1.0))).grouped(g),
          o.divergence_ratio);
    visit(FieldInfo("newton_backbone_threshold", "A contact counts for the backbone (the unknown "
                                                 "grains) when N exceeds this fraction of <N>; 0: "
                                                 "every touching contact")
              .in(closed_open_range(0.0, 1.0)).grouped(g),
          o.backbone_threshold);
    visit(FieldInfo("newton_rotation_bound", "mu > 0: step bound on rotations, |a theta| <= this "
                                             "x the mean overlap (translations: 1 x)")
              .in(at_least(1.0)).grouped(g),
          o.rotation_step_bound);
    visit(FieldInfo("increments_per_decade", "Pressure increments per decade of P change "
                                             "(friction is incremental)")
              .in(open_closed_range(0.0, 1000.0)).grouped(g),
          o.increments_per_decade);
    visit(FieldInfo("newton_unsettled", "mu = 0: iterate with shifted steps even when the start "
                                        "has negative curvature, instead of declining at once")
              .grouped(g),
          o.allow_unsettled_start);
    visit(FieldInfo("exact_linear_solves", "mu > 0: every GMRES system to 1e-10 instead of the "
                                           "inexact-Newton forcing terms (for comparison)")
              .grouped(g).flag_sets_false(),
          o.inexact);
    visit(FieldInfo("fresh_factors", "mu > 0: a fresh preconditioner factor for every GMRES "
                                     "solve instead of reusing the last one (for comparison)")
              .grouped(g).flag_sets_false(),
          o.reuse_factors);
    visit(FieldInfo("double_precision_preconditioner", "mu > 0: factorise and apply the "
                                                       "preconditioner in double precision "
                                                       "(CHOLMOD) instead of single (for comparison)")
              .grouped(g).flag_sets_false(),
          o.single_precision_preconditioner);
    visit(FieldInfo("newton_max_iterations", "Newton iterations per increment")
              .in(closed_range(1.0, 1e6)).programmatic(), o.max_iterations);
    visit(FieldInfo("newton_settle_iterations", "Not settled after this many iterations unless "
                                                "the residual fell below settle_ratio x its start")
              .in(closed_range(1.0, 1e6)).programmatic(), o.settle_iterations);
    visit(FieldInfo("newton_stall_iterations", "Gives up when the residual was not halved in this "
                                               "many iterations")
              .in(closed_range(1.0, 1e6)).programmatic(), o.stall_iterations);
    visit(FieldInfo("newton_settle_ratio", "See newton_settle_iterations")
              .in(open_closed_range(0.0, 1.0)).programmatic(), o.settle_ratio);
    visit(FieldInfo("newton_fixed_statuses", "mu > 0: stick/slip statuses fixed during a pass "
                                             "instead of return mapping at every evaluation")
              .programmatic(), o.fixed_statuses);
    visit(FieldInfo("newton_max_status_passes", "Return-mapping passes per increment")
              .in(closed_range(1.0, 1e6)).programmatic(), o.max_status_passes);
    visit(FieldInfo("newton_max_backtracks", "Backtracking halvings per line search")
              .in(closed_range(0.0, 60.0)).programmatic(), o.max_backtracks);
    visit(FieldInfo("newton_armijo", "Armijo constant of the line search")
              .in(open_range(0.0, 0.5)).programmatic(), o.armijo);
    visit(FieldInfo("newton_skin", "Neighbour-search skin, in mean diameters")
              .in(open_closed_range(0.0, 1.0)).programmatic(), o.skin);
    visit(FieldInfo("newton_rattler_margin", "Rattlers are moved this fraction of the mean "
                                             "overlap beyond contact")
              .in(open_closed_range(0.0, 1.0)).programmatic(), o.rattler_margin);
    visit(FieldInfo("newton_rattler_load", "A rattler is freed only if no contact carries more "
                                           "than this fraction of <N>")
              .in(at_least(0.0)).programmatic(), o.rattler_load);
  }
  void validate() const;  // throws InputError naming the field, its value and the range
};

// SolveCost: iterations (linear solves accepted or not), factorizations, krylov_iterations
// (mu > 0, linear solver auto), wall_seconds.
struct NewtonSummary : SolveCost {
  Termination termination = Termination::NoConvergence;
  std::string message;
  bool lost_rigidity = false;  // singular / indefinite stiffness with no descent
  // Not in the basin of an equilibrium: mu = 0 and the stiffness has negative curvature
  // at the start, or the settle rule above fired. Termination is NoConvergence.
  bool not_settled = false;
  // The line search could not reduce residuals already below 1e-7: the floor set by
  // round-off in the positions (~ kappa/2 * ulp(L)/a P a^2 per contact). Termination is
  // NoConvergence; relax() accepts the state if the user's criteria hold.
  bool round_off_limited = false;
  double round_off_floor = 0.0;  // NetworkModel::round_off_floor() of the final state, P a^2
  // GMRES solves that stagnated short of their tolerance and were accepted as inexact
  // Newton steps (relative residual <= 1e-3 in inexact mode, 1e-6 with exact solves;
  // BorderedSolver::set_stagnation_tolerance).
  long stagnated_solves = 0;
  long residual_evaluations = 0;
  int increments = 0;
  long status_passes = 0;      // return-mapping updates that changed some status
  // Newton steps (of every shift tried) whose length rotation_step_bound set.
  long rotation_bounded_steps = 0;
  int rattlers = 0;            // grains outside the backbone at the end
  int sliding = 0;             // contacts with slip status at the end
  std::string linear_solver;   // back-end of the last factorisation
  // Where the time went (within wall_seconds): assembling the stiffness (evaluate with
  // K), the linear solves (factorisations included), the factorisations alone.
  double assembly_seconds = 0.0;
  double linear_seconds = 0.0;
  double factorization_seconds = 0.0;
  EquilibriumReport residual;  // of the final state (static forces; no velocities)
  bool equilibrium() const { return termination == Termination::Converged; }
};

class NewtonSolver {
 public:
  explicit NewtonSolver(NewtonOptions options);  // validates

  // Moves `packing` to equilibrium at target.pressure. Leaves the packing in its last
  // state, history written (velocities zero), whatever the termination. The interrupt hook
  // is checked once per iteration; on_iteration receives every iterate (newton_run.hpp).
  // Throws InputError when the target is invalid.
  NewtonSummary run(Packing& packing, const SolveTarget& target);

 private:
  NewtonOptions opt_;
};

}  // namespace granpack
