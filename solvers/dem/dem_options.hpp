#pragma once
// Options and Summary of the DEM relaxation (STYLE.md 6): every field has a default from
// the paper or from the design card, and validate() names the bad field and its range.
#include <functional>
#include <limits>
#include <string>

#include "analysis/equilibrium.hpp"
#include "common/termination.hpp"
#include "model/packing.hpp"

namespace granpack {

struct DemProgress {
  long step = 0;
  double time = 0.0;          // simulated time, in sqrt(m/(aP))
  double mean_stress = 0.0;   // tr(sigma)/3, Pa
  double solid_fraction = 0.0;
  double coordination = 0.0;  // 2 * touching pairs / n
  EquilibriumReport residual; // last equilibrium check
};

// Stress: the cell follows sigma_aa -> P (the paper's scheme). Fixed: the cell does not
// move and the run ends only at max_steps (collisions, tests, constant-volume runs).
// Strain: the cell moves to strain_target (L_a -> (1 + e_a) L_a from the lengths at the
// start, |eps_dot_a| within the inertia bound) and is held there; the run ends when the
// force, moment and energy criteria hold (the stress is what the strain gives: relax
// --strain).
enum class CellControl { Stress, Fixed, Strain };

struct DemOptions {
  CellControl cell_control = CellControl::Stress;
  // CellControl::Strain: e_a, relative to the cell at the start of run(). |e_a| < 0.1.
  Vec3 strain_target = Vec3::Zero();
  // Target pressure P, Pa; sigma_aa -> P on every axis. Required (> 0).
  double pressure = 0.0;
  // The paper's four equilibrium criteria (eps_F = 1e-4, eps_E = 1e-7).
  EquilibriumCriteria criteria;
  // Bound on the inertia number I = eps_dot sqrt(m/(aP)), eq. (8): |eps_dot_alpha| is
  // clamped to inertia_max sqrt(aP/m). Paper: 1e-3 on compression, 1e-4 on decompression.
  double inertia_max = 1e-3;
  // The bound on contraction alone (eps_dot < 0), if > 0; 0: inertia_max both ways.
  // An unloading step expands the cell; when its network starts to fail (sliding, the
  // stress falling below P) the cell must contract to catch it, and a bound of 1e-5 on
  // that contraction lets a D network collapse (docs/validation.md). A cycle's down
  // levels set it (CycleOptions::inertia_down_contraction, 1e-3).
  double inertia_max_contraction = 0.0;
  // Step budget; the run stops (status NoConvergence) after this many steps.
  long max_steps = 20'000'000;
  // dt = time_step_fraction * sqrt(m_min / K_N,max), K_N,max over the current contacts and
  // never below K_N at the typical deflection h = a / kappa.
  double time_step_fraction = 0.1;
  // Verlet skin, in mean diameters.
  double skin = 0.05;
  // Cell "mass" M in M L_a'' = (sigma_aa - P) Omega / L_a: this factor times the total
  // grain mass makes the cell respond on the time scale of the sample's slowest
  // acoustic mode.
  double cell_mass_factor = 1.0;
  // Viscous damping of the cell motion, as a fraction of critical for the affine stiffness.
  double cell_damping = 1.0;
  // Free rattlers: a grain without any contact keeps its spin forever (there is no
  // tangential viscosity) and flies freely between cage walls, so the kinetic-energy
  // criterion may never hold although the force network is at rest. When the force,
  // moment and stress criteria hold but the energy one does not, grains that touch
  // nothing are stopped. They carry no force: the backbone's equilibrium is unchanged.
  bool quench_free_grains = true;
  // Steps between equilibrium checks (each check is O(n)).
  int check_interval = 10;
  // Threads of the pair loop (OpenMP; a build without it runs 1); 0 = one per core. Each
  // thread sums its share of the pairs into its own grain arrays, which are then added per
  // grain: the same count gives the same bits on every run, another count another
  // round-off. 1 is the serial loop (pair order). Measured on 2 cores, n = 4000: 1.2x
  // (mu = 0.3) to 1.6x (mu = 0) (docs/performance.md). Range [0, 1024].
  int threads = 1;
  // Grains renumbered along a Morton curve through the cell at every pair-list rebuild
  // (dem/grain_order.hpp) when n >= this; 0: never. The physics is the same, the round-off
  // not (the sums run in another order). The user's numbering is restored in every state
  // the solver hands back. Below the threshold the grains' data fit in the caches and the
  // order buys nothing (docs/performance.md); the default keeps the small packings (the
  // regression states among them) on their bits. Range [0, 1e9].
  int renumber_min_grains = 1000;
  // Progress callback, called at most every progress_seconds of wall time (empty: none).
  std::function<void(const DemProgress&)> progress;
  double progress_seconds = 2.0;
  // Stops when this returns true (e.g. an interrupt flag); checked with progress.
  std::function<bool()> interrupted;
  // Called with a copy of the current state (positions wrapped, contact history stored,
  // target pressure set: what run() leaves) and the step count, at most every
  // checkpoint_seconds of wall time (empty: none). A run killed outright (SIGKILL, a
  // batch system's time limit, a power cut) can go on from the last copy: run() started
  // on it continues the trajectory to the integrator's accuracy (velocities, cell strain
  // rate and tangential history are in the state; the first half kick uses viscous forces
  // at v(n+1) instead of v(n+1/2), an O(dt) difference, and positions are wrapped).
  std::function<void(const Packing&, long step)> checkpoint;
  double checkpoint_seconds = 300.0;

  // The tuning fields (model/option_fields.hpp); pressure, criteria and the hooks are the
  // commands' own options.
  template <class Self, class Visit>
  static void for_each_field(Self& o, Visit&& visit) {
    visit(FieldInfo("imax", "Bound on the inertia number I = eps_dot sqrt(m/(aP)) of the cell "
                            "motion (paper: 1e-3 up, 1e-4 down)")
              .in(open_range(0.0, 1.0)),
          o.inertia_max);
    visit(FieldInfo("imax_contraction", "Bound on I while the cell contracts, if > 0 (0: --imax "
                                        "both ways); a failing unloaded network needs it "
                                        "(docs/validation.md)")
              .in(closed_open_range(0.0, 1.0)).grouped(kDemTuning),
          o.inertia_max_contraction);
    visit(FieldInfo("max_steps", "DEM step budget; past it the run stops, writes its state and "
                                 "exits 3")
              .in(at_least(0.0)).grouped(kDemTuning).not_recorded(),
          o.max_steps);
    visit(FieldInfo("dt_fraction", "Time step as a fraction of sqrt(m / K_N,max)")
              .in(open_range(0.0, 0.5)).grouped(kDemTuning),
          o.time_step_fraction);
    visit(FieldInfo("skin", "Verlet skin, in mean diameters").in(open_range(0.0, 1.0)).grouped(kDemTuning),
          o.skin);
    visit(FieldInfo("cell_mass", "Cell mass M in units of the total grain mass")
              .in(above(0.0)).grouped(kDemTuning),
          o.cell_mass_factor);
    visit(FieldInfo("cell_damping", "Cell damping, fraction of critical for the affine stiffness")
              .in(at_least(0.0)).grouped(kDemTuning),
          o.cell_damping);
    visit(FieldInfo("threads", "Threads of the DEM force loop (0: one per core); the same count "
                               "gives the same bits, another count another round-off")
              .in(closed_range(0.0, 1024.0)).grouped(kDemTuning).not_recorded(),
          o.threads);
    visit(FieldInfo("renumber_min_grains", "DEM: renumber the grains along a Morton curve at "
                                           "pair-list rebuilds from this many grains (0: never); "
                                           "the same physics, another round-off")
              .in(closed_range(0.0, 1e9)).grouped(kDemTuning).not_recorded(),
          o.renumber_min_grains);
    visit(FieldInfo("check_interval", "DEM steps between equilibrium checks")
              .in(closed_range(1.0, 1e6)).programmatic(),
          o.check_interval);
    visit(FieldInfo("quench_free_grains", "Stop grains that touch nothing once the force, moment "
                                          "and stress criteria hold")
              .programmatic(),
          o.quench_free_grains);
  }
  void validate() const;  // throws InputError
};

struct DemSummary {
  Termination termination = Termination::NoConvergence;
  std::string message;
  long steps = 0;
  long rebuilds = 0;
  long quenched = 0;  // free grains stopped (see DemOptions::quench_free_grains)
  double simulated_time = 0.0;  // in sqrt(m/(aP))
  double wall_seconds = 0.0;
  // Least mean static stress (tr sigma / 3 of eq. 5 without the viscous forces: elastic
  // contact forces and the grains' kinetic term) over the run's checks, the start
  // included, relative to the target P. A rigid network stays of order 1 (a sqrt(10)
  // loading step starts at 0.32); far below (D unloading at I <= 1e-5 both ways: 1e-4)
  // the network lost its rigidity on the way and jammed again (docs/cycle.md, collapses).
  double min_stress_ratio = std::numeric_limits<double>::quiet_NaN();
  EquilibriumReport residual;  // of the final state, from the solver's own total forces
  bool equilibrium() const { return termination == Termination::Converged; }
};

}  // namespace granpack
