#pragma once
// What a long solve needs from Python while it runs without the GIL: Ctrl-C and a progress
// callback, through the solvers' own hooks: SolveTarget::interrupted and
// SolveTarget::on_iteration (IterationSummary), or DemOptions' for a preparation. The
// interrupt hook takes the GIL at most every kSignalCheckSeconds to run
// PyErr_CheckSignals; the callback gets each Newton iterate and the DEM's and minimisers'
// reports at most every `progress_seconds`. A KeyboardInterrupt (or any exception the
// callback raises) stops the solve cleanly; rethrow() raises it, with the state at the
// interruption as its `state` attribute, once that state is stored.
#include <pybind11/pybind11.h>

#include <chrono>
#include <memory>

#include "common/solve_target.hpp"
#include "dem/dem_options.hpp"
#include "protocol/pressure_cycle.hpp"
#include "relax/relaxer.hpp"

namespace granpack::python {

class SolveHooks {
 public:
  // progress: None or a callable taking one dict (iteration_dict).
  SolveHooks(pybind11::object progress, double progress_seconds);
  ~SolveHooks();  // with the GIL held

  void attach(RelaxOptions& relax);  // its target
  void attach(DemOptions& dem);      // prepare (DemProgress as an IterationSummary)
  void attach(CycleOptions& cycle);  // every level's target

  // Without the GIL: true once Ctrl-C was pressed or the callback raised.
  bool interrupted();
  void report(const IterationSummary& s);
  // With the GIL: raises the stored Python exception, if any, with .state = `state`.
  void rethrow(pybind11::handle state);

 private:
  pybind11::object callback_;
  double progress_seconds_;
  std::chrono::steady_clock::time_point last_call_, last_check_;
  std::unique_ptr<pybind11::error_already_set> error_;
};

// An IterationSummary as a dict: source ("dem", "newton", "lbfgs", "fire"), iteration,
// the residuals (max_force_residual, max_moment_residual, stress_error, kinetic_energy),
// dem's time, mean_stress, solid_fraction, coordination, newton's increment, increments,
// contacts, sliding, rattlers, dofs, and the cost so far (factorizations,
// krylov_iterations, residual_evaluations, wall_seconds).
pybind11::dict iteration_dict(const IterationSummary& s);

}  // namespace granpack::python
