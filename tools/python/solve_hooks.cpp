#include "solve_hooks.hpp"

namespace granpack::python {

namespace py = pybind11;

namespace {
// How often the solver looks for Ctrl-C, s (DemOptions::progress_seconds).
constexpr double kSignalCheckSeconds = 0.1;
}  // namespace

SolveHooks::SolveHooks(py::object progress, double progress_seconds)
    : callback_(std::move(progress)),
      progress_seconds_(progress_seconds),
      last_call_(std::chrono::steady_clock::now()) {}

SolveHooks::~SolveHooks() = default;

void SolveHooks::attach(DemOptions& dem) {
  dem.progress_seconds = kSignalCheckSeconds;
  dem.progress = [this](const DemProgress& p) { progress(p); };
  dem.interrupted = [this] { return interrupted(); };
}

bool SolveHooks::check_signals() {
  if (PyErr_CheckSignals() != 0) error_ = std::make_unique<py::error_already_set>();
  return error_ != nullptr;
}

bool SolveHooks::interrupted() {
  if (error_) return true;
  py::gil_scoped_acquire gil;
  return check_signals();
}

void SolveHooks::progress(const DemProgress& p) {
  if (error_ || callback_.is_none()) return;
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_call_).count() < progress_seconds_) return;
  last_call_ = now;
  py::gil_scoped_acquire gil;
  py::dict d;
  d["step"] = p.step;
  d["time"] = p.time;
  d["mean_stress"] = p.mean_stress;
  d["solid_fraction"] = p.solid_fraction;
  d["coordination"] = p.coordination;
  d["max_force_residual"] = p.residual.max_force_residual;
  d["stress_error"] = p.residual.stress_error;
  d["kinetic_energy"] = p.residual.kinetic_energy;
  try {
    callback_(d);
  } catch (py::error_already_set& e) {
    error_ = std::make_unique<py::error_already_set>(std::move(e));
  }
}

void SolveHooks::rethrow() {
  if (!error_) return;
  py::error_already_set e = std::move(*error_);
  error_.reset();
  throw e;
}

}  // namespace granpack::python
