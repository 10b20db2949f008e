#pragma once
// What every back-end's run() is asked to reach (STYLE.md 14): the target pressure, the
// paper's equilibrium criteria, the interrupt hook and the per-iteration callback. DEM,
// Newton, L-BFGS and FIRE receive it; their Options structs hold only how they get there.
#include <functional>

#include "analysis/equilibrium.hpp"
#include "common/iteration_summary.hpp"

namespace granpack {

struct SolveTarget {
  // Target pressure P, Pa: sigma_aa -> P on every axis. Required (> 0).
  double pressure = 0.0;
  // The paper's four equilibrium criteria (eps_F = 1e-4, eps_E = 1e-7). DEM stops on them;
  // the quasistatic solvers go to their own tolerance, and relax() judges their result by
  // these (kinetic energy 0).
  EquilibriumCriteria criteria;
  // The run stops (Termination::Interrupted) when this returns true; empty: never.
  std::function<bool()> interrupted;
  // Called with each iteration's summary (iteration_summary.hpp says how often); empty:
  // none.
  std::function<void(const IterationSummary&)> on_iteration;

  bool interrupt_requested() const { return interrupted && interrupted(); }
  void report(const IterationSummary& s) const {
    if (on_iteration) on_iteration(s);
  }
  void validate() const;  // throws InputError naming the field, its value and the range
};

// A target at pressure P with the default criteria and no hooks.
inline SolveTarget target_pressure(double pressure) {
  SolveTarget t;
  t.pressure = pressure;
  return t;
}

}  // namespace granpack
