#pragma once
// The isotropic pressure cycle of paper section III.A: P goes P0 -> Pmax -> P0 in steps of
// a factor sqrt(10), and every level is an equilibrium state by the paper's four criteria
// (analysis/equilibrium.hpp), reached by relax() (solvers/relax) with the strain rate
// bounded by I <= I_max (eq. (8)): 1e-3 on the way up, 1e-4 on the way down.
//
// Levels (cycle_levels):
//   level 0        P0, branch up: the input relaxed at P0 once mu is set (mu = 0.3 for
//                  every quasistatic step: "the lubricant ceases to operate", sec. III.A)
//   levels 1..K    P0 f^k, branch up, for P0 f^k < Pmax; the top level K is Pmax itself
//                  (a last P0 f^k within 1e-9 relative of Pmax is snapped to Pmax; if the
//                  grid misses Pmax, Pmax is added as a shorter last step)
//   levels K+1..2K the up pressures below Pmax in reverse order, branch down, ending at
//                  P0: down levels have exactly the up pressures, so that Delta Phi_irr(P)
//                  (eq. (14)) compares states at equal P.
// This file does one level in memory; protocol/cycle_run.hpp runs a whole cycle into a
// directory (table, states, resume).
#include <functional>
#include <string>
#include <vector>

#include "dem/dem_options.hpp"
#include "model/packing.hpp"
#include "relax/relaxer.hpp"

namespace granpack {

enum class Branch { Up, Down };
std::string to_string(Branch b);  // "up", "down"

struct CycleLevel {
  int index = 0;
  Branch branch = Branch::Up;
  double pressure = 0.0;  // Pa
};

// At most this many levels (up and down): 500 steps each way, 50 times the paper's
// 1 kPa -> 100 MPa in sqrt(10) steps. Each level is a whole relaxation: a finer grid is a
// typo, not a protocol.
constexpr int kMaxCycleLevels = 1001;

// Throws InputError unless 0 < p0 <= pmax, factor > 1 and the cycle has at most
// kMaxCycleLevels levels.
std::vector<CycleLevel> cycle_levels(double p0, double pmax, double factor);

struct CycleOptions {
  // P0, Pa. <= 0: the input state's pressure (Packing::pressure).
  double initial_pressure = 0.0;
  // Pmax, Pa. Paper: 100 MPa (kappa ~ 84); shorter A cycles to 0.316 and 1 MPa.
  double max_pressure = 1e8;
  // Ratio of successive levels. Paper: sqrt(10).
  double factor = 3.1622776601683795;
  // Bounds on the inertia number I, eq. (8), on the up and down branches. Paper: 1e-3 and
  // 1e-4 (1e-5 down for D).
  double inertia_up = 1e-3;
  double inertia_down = 1e-4;
  // The down branch's bound on the cell's contraction alone, if > 0 (0: inertia_down both
  // ways, as before 2026-12-21). Default: the paper's compression bound, 1e-3. Unloading
  // expands the cell; when the network starts to fail (sliding, the stress below P) the
  // cell must contract to hold it. With inertia_down = 1e-5 both ways every D sample
  // (n = 1000) collapsed on unloading, with the contraction at 1e-3 none did; at 1e-4
  // (A, C) the contraction never reaches the bound (the same bits either way;
  // docs/validation.md, "The unloading bound"). The paper warns against the expansion.
  double inertia_down_contraction = 1e-3;
  // Friction coefficient of every level, level 0 included. Paper: 0.3; 0 gives the A0
  // series.
  double friction = 0.3;
  // Back-end of the per-level relaxation (relax/relaxer.hpp).
  SolverKind solver = SolverKind::Dem;
  // auto: each level after the first of a branch starts its DEM stage one retry factor
  // looser than the tolerance from which the level before converged by Newton
  // (next_switch_tolerance); false: at AutoOptions' switch tolerance at every level.
  bool carry_switch_tolerance = true;
  // Criteria, step budget, time step, cell parameters, progress and interrupt hooks;
  // pressure, inertia_max and cell_control are set per level.
  DemOptions dem;
  // The quasistatic back-ends of every level, as for `relax` (relax/relaxer.hpp): Newton's
  // target and tuning, auto's switch tolerance and attempts, the minimisers (mu = 0).
  // Each level's SolveTarget takes the level's pressure and dem's criteria and interrupt
  // hook; with carry_switch_tolerance the first level of a branch starts at
  // automatic.switch_tol_force and the later ones carry theirs.
  NewtonOptions newton;
  AutoOptions automatic;
  MinimizeOptions minimize;
  // Every level's per-iteration callback (SolveTarget::on_iteration: Newton's iterates,
  // the DEM's and minimisers' progress reports); empty: none.
  std::function<void(const IterationSummary&)> on_iteration;

  // The cycle's own fields (model/option_fields.hpp); dem, newton, automatic and minimize
  // have their lists.
  template <class Self, class Visit>
  static void for_each_field(Self& o, Visit&& visit) {
    visit(FieldInfo("pmin", "P0, Pa: first and last level (0: the input state's pressure)")
              .in(at_least(0.0)).not_recorded(),  // recorded resolved, as p0
          o.initial_pressure);
    visit(FieldInfo("pmax", "Highest pressure Pmax, Pa (paper: 1e8)").in(above(0.0)), o.max_pressure);
    visit(FieldInfo("factor", "Ratio of successive pressure levels (paper: sqrt(10) = 3.16228)")
              .in(above(1.0)),
          o.factor);
    visit(FieldInfo("imax_up", "Bound on I = eps_dot sqrt(m/(aP)) on the way up (paper: 1e-3)")
              .in(open_range(0.0, 1.0)),
          o.inertia_up);
    visit(FieldInfo("imax_down", "Bound on I on the way down (paper: 1e-4; 1e-5 for D)")
              .in(open_range(0.0, 1.0)),
          o.inertia_down);
    visit(FieldInfo("imax_down_contraction", "On the way down, the bound on I while the cell "
                                             "contracts, if > 0 (0: --imax-down both ways); D at "
                                             "--imax-down 1e-5 both ways collapses "
                                             "(docs/validation.md)")
              .in(closed_open_range(0.0, 1.0)),
          o.inertia_down_contraction);
    visit(FieldInfo("mu", "Friction coefficient of every level, level 0 included (paper: 0.3; 0 "
                          "for the A0 series)")
              .in(at_least(0.0)),
          o.friction);
    visit(FieldInfo("solver", "Back-end of each level's relaxation: dem, newton, auto (DEM then "
                              "Newton), lbfgs or fire (mu = 0 only); see docs/solvers.md"),
          choice(o.solver, {"dem", "newton", "auto", "lbfgs", "fire"}, to_string,
                 solver_kind_from_string));
    visit(FieldInfo("fixed_switch_tol", "auto: start every level's DEM stage at --switch-tol "
                                        "instead of one retry factor looser than the tolerance "
                                        "the level before converged from (for comparison)")
              .grouped(kAutoStrategy).flag_sets_false(),
          o.carry_switch_tolerance);
  }
  void validate() const;  // throws InputError
};

// The options relax() gets for `level` of a cycle run with `options`: the back-end
// options above, dem with the level's pressure, inertia bound and stress control.
RelaxOptions level_relax_options(const CycleOptions& options, const CycleLevel& level);

// One row of the cycle table (docs/cycle.md). pressure and kappa are the level's target
// P and (E~/P)^(2/3); the rest is measured on the equilibrated state.
// SolveCost: what the level cost (RelaxSummary's counts, and the level's wall time).
struct CycleRow : SolveCost {
  CycleLevel level;
  double kappa = 0, phi = 0, z = 0, z_star = 0, x0 = 0, Z2 = 0, M1 = 0, M2 = 0;
  double w_tilde = 0, Z53_tilde = 0;  // eqs. (12)-(13), analysis/elastic_energy.hpp
  double max_force_residual = 0;      // max force component, in P a^2
  long steps = 0;                     // DEM steps + quasistatic iterations of the level
  // RelaxSummary::min_stress_ratio: the least mean static stress of the level's DEM
  // stages relative to P (NaN: no DEM ran, or a table written before the column).
  double min_stress_ratio = std::numeric_limits<double>::quiet_NaN();
  // auto: the switch tolerance carried from this level to the next on its branch
  // (next_switch_tolerance; 0: none recorded, the next level starts at AutoOptions' own).
  double next_switch_tol = 0;
};

struct LevelOutcome {
  CycleRow row;
  RelaxSummary summary;
};

// Sets mu = options.friction on `packing` and relaxes it to equilibrium at the level's
// pressure, I bounded by the branch's inertia bound. The packing is left in its last
// state whatever the outcome; the row is filled in every case.
// switch_tol_force (auto): the DEM tolerance of the first Newton attempt; <= 0: the
// default (AutoOptions). The energy tolerance is scaled with it.
LevelOutcome run_level(Packing& packing, const CycleLevel& level, const CycleOptions& options,
                       double switch_tol_force = 0.0);

// auto over a cycle: the switch tolerance of the next level on the same branch, after a
// level that ended with `summary`: one retry_factor looser than the DEM tolerance from
// which its Newton attempt converged (RelaxSummary::newton_switch_tol), or than the
// user's criteria `final_tol` when no attempt did; never looser than `base`
// (AutoOptions::switch_tol_force). Why: on unloading the network creeps; at n = 4000 (A
// cycle, 2026-12-18) each of the levels from 316 kPa down failed from DEM's 1e-2 and
// 1e-3 states and converged from 1e-4, the failed attempts costing 5-20 s a level. One
// notch looser, not the tolerance itself: starting at the user's criteria makes auto's
// DEM stage DEM's whole run, which a creep can make long where the level before needed
// it and this one does not (D, n = 1000: 51 s for a level whose attempt from 1e-3
// converges in 4.8 s; docs/solvers.md, "--solver auto").
double next_switch_tolerance(const RelaxSummary& summary, double base, double final_tol,
                             double retry_factor);

// The row of a state already at the level (residuals and cost from `summary`).
CycleRow make_row(const Packing& packing, const CycleLevel& level, const RelaxSummary& summary,
                  double wall_seconds);

}  // namespace granpack
