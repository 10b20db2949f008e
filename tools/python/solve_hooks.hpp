#pragma once
// What a long solve needs from Python while it runs without the GIL: Ctrl-C and a progress
// callback. The solver polls `interrupted` from its progress check (every tenth of a
// second here); the hook takes the GIL only then, runs PyErr_CheckSignals, and calls the
// user's callback at most every `progress_seconds`. A KeyboardInterrupt (or any exception
// the callback raises) stops the solve cleanly; rethrow() raises it once the state at the
// interruption is stored back in the Python State.
#include <pybind11/pybind11.h>

#include <chrono>
#include <memory>

#include "dem/dem_options.hpp"

namespace granpack::python {

class SolveHooks {
 public:
  // progress: None or a callable taking one dict (step, time, mean_stress, solid_fraction,
  // coordination, max_force_residual, stress_error, kinetic_energy).
  SolveHooks(pybind11::object progress, double progress_seconds);
  ~SolveHooks();  // with the GIL held
  // Points dem's progress and interrupt hooks here (the other back-ends take dem's).
  void attach(DemOptions& dem);
  // Without the GIL: true once Ctrl-C was pressed or the callback raised.
  bool interrupted();
  void progress(const DemProgress& p);
  // With the GIL: raises the stored Python exception, if any.
  void rethrow();

 private:
  bool check_signals();
  pybind11::object callback_;
  double progress_seconds_;
  std::chrono::steady_clock::time_point last_call_;
  std::unique_ptr<pybind11::error_already_set> error_;
};

}  // namespace granpack::python
