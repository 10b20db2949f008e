#include "solve_hooks.hpp"

#include <algorithm>

#include "dem/dem_solver.hpp"

namespace granpack::python {

namespace py = pybind11;

namespace {
using Clock = std::chrono::steady_clock;
// How often the solve looks for Ctrl-C, s: DEM's and the minimisers' report interval, and
// the least time between two PyErr_CheckSignals.
constexpr double kSignalCheckSeconds = 0.1;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
}  // namespace

py::dict iteration_dict(const IterationSummary& s) {
  py::dict d;
  d["source"] = to_string(s.source);
  d["iteration"] = s.iteration;
  d["max_force_residual"] = s.residual.max_force_residual;
  d["max_moment_residual"] = s.residual.max_moment_residual;
  d["stress_error"] = s.residual.stress_error;
  d["kinetic_energy"] = s.residual.kinetic_energy;
  d["time"] = s.time;
  d["mean_stress"] = s.mean_stress;
  d["solid_fraction"] = s.solid_fraction;
  d["coordination"] = s.coordination;
  d["increment"] = s.increment;
  d["increments"] = s.increments;
  d["contacts"] = s.contacts;
  d["sliding"] = s.sliding;
  d["rattlers"] = s.rattlers;
  d["dofs"] = s.dofs;
  d["factorizations"] = s.factorizations;
  d["krylov_iterations"] = s.krylov_iterations;
  d["residual_evaluations"] = s.residual_evaluations;
  d["wall_seconds"] = s.wall_seconds;
  return d;
}

SolveHooks::SolveHooks(py::object progress, double progress_seconds)
    : callback_(std::move(progress)),
      progress_seconds_(progress_seconds),
      last_call_(Clock::now()),
      last_check_(Clock::now()) {}

SolveHooks::~SolveHooks() = default;

// DEM and the minimisers report (and look at the interrupt hook) every
// kSignalCheckSeconds; Newton at every iterate.
void SolveHooks::attach(RelaxOptions& relax) {
  relax.dem.progress_seconds = std::min(relax.dem.progress_seconds, kSignalCheckSeconds);
  relax.minimize.progress_seconds = std::min(relax.minimize.progress_seconds, kSignalCheckSeconds);
  relax.target.interrupted = [this] { return interrupted(); };
  relax.target.on_iteration = [this](const IterationSummary& s) { report(s); };
}

void SolveHooks::attach(DemOptions& dem) {
  dem.progress_seconds = std::min(dem.progress_seconds, kSignalCheckSeconds);
  dem.interrupted = [this] { return interrupted(); };
  dem.progress = [this](const DemProgress& p) { report(iteration_summary(p)); };
}

// A level's target takes the cycle's dem.interrupted and on_iteration
// (level_relax_options); dem and the minimisers report often enough to be stopped.
void SolveHooks::attach(CycleOptions& cycle) {
  cycle.dem.progress_seconds = std::min(cycle.dem.progress_seconds, kSignalCheckSeconds);
  cycle.minimize.progress_seconds = std::min(cycle.minimize.progress_seconds, kSignalCheckSeconds);
  cycle.dem.interrupted = [this] { return interrupted(); };
  cycle.on_iteration = [this](const IterationSummary& s) { report(s); };
}

bool SolveHooks::interrupted() {
  if (error_) return true;
  if (since(last_check_) < kSignalCheckSeconds) return false;
  last_check_ = Clock::now();
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) error_ = std::make_unique<py::error_already_set>();
  return error_ != nullptr;
}

void SolveHooks::report(const IterationSummary& s) {
  if (error_ || callback_.is_none()) return;
  const bool every_iterate = s.source == IterationSource::Newton;
  if (!every_iterate && since(last_call_) < progress_seconds_) return;
  last_call_ = Clock::now();
  py::gil_scoped_acquire gil;
  try {
    callback_(iteration_dict(s));
  } catch (py::error_already_set& e) {
    error_ = std::make_unique<py::error_already_set>(std::move(e));
  }
}

void SolveHooks::rethrow(py::handle state) {
  if (!error_) return;
  py::error_already_set e = std::move(*error_);
  error_.reset();
  if (state) {
    try {
      e.value().attr("state") = state;
    } catch (py::error_already_set&) {  // an exception that takes no attribute
    }
  }
  throw e;
}

}  // namespace granpack::python
