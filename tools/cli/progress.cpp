#include "progress.hpp"

#include <unistd.h>

#include <csignal>
#include <cstdio>

#include "dem/dem_solver.hpp"

namespace granpack::cli {

namespace {
volatile std::sig_atomic_t g_interrupted = 0;  // the one piece of process state: signals
extern "C" void on_signal(int) { g_interrupted = 1; }
}  // namespace

void install_interrupt_handler() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}
bool interrupted() { return g_interrupted != 0; }

ProgressPrinter::ProgressPrinter(bool quiet, std::string label)
    : quiet_(quiet), tty_(isatty(fileno(stderr)) != 0), label_(std::move(label)) {}

ProgressPrinter::~ProgressPrinter() {
  if (live_line_open_) std::fputc('\n', stderr);
}

void ProgressPrinter::operator()(const IterationSummary& s) {
  if (quiet_ || s.source == IterationSource::Newton) return;
  if (tty_) std::fputs("\r\033[K", stderr);
  const EquilibriumReport& r = s.residual;
  if (s.source == IterationSource::Dem) {
    std::fprintf(stderr,
                 "%s step %ld  t %.4g  P %.4g Pa  phi %.5f  z %.3f  |F| %.2e  |M| %.2e  "
                 "dsigma %.2e  Ek %.2e",
                 label_.c_str(), s.iteration, s.time, s.mean_stress, s.solid_fraction,
                 s.coordination, r.max_force_residual, r.max_moment_residual, r.stress_error,
                 r.kinetic_energy);
  } else {
    std::fprintf(stderr, "%s %s: %ld %s, force residual %.3g P a^2, stress error %.3g",
                 label_.c_str(), to_string(s.source).c_str(), s.iteration,
                 s.source == IterationSource::Lbfgs ? "evaluations" : "steps",
                 r.max_force_residual, r.stress_error);
  }
  if (tty_) {
    live_line_open_ = true;
  } else {
    std::fputc('\n', stderr);
  }
  std::fflush(stderr);
}

void ProgressPrinter::operator()(const DemProgress& p) { (*this)(iteration_summary(p)); }

namespace {

void trace_worst(const char* what, const WorstGrain& w) {
  if (w.grain < 0) return;
  std::fprintf(stderr, "%s grain %d (%d contacts, %d sliding%s)", what, w.grain, w.contacts,
               w.sliding, w.unknown ? "" : ", not an unknown");
}

}  // namespace

void trace_newton(const IterationSummary& s) {
  if (s.source != IterationSource::Newton) return;
  if (s.step_taken) {
    std::fprintf(stderr, "  step %.3g (cap %.3g%s), shift %.1e, linear residual %.2e", s.step_length,
                 s.step_cap, s.rotation_bounded ? ", by a rotation" : "", s.shift, s.linear_residual);
    if (s.step_krylov_iterations > 0)
      std::fprintf(stderr, "; %ld GMRES iterations, %ld factorisation(s), forcing term %.2g",
                   s.step_krylov_iterations, s.step_factorizations, s.forcing_term);
    std::fputc('\n', stderr);
  }
  const EquilibriumReport& r = s.residual;
  std::fprintf(stderr,
               "newton inc %d/%d it %ld: |F| %.3e P a^2, |M| %.3e, stress %.3e, contacts %d, "
               "sliding %d (|T_tr|/muN: slip min %.3g, stick max %.3g), rattlers %d, dofs %d\n",
               s.increment, s.increments, s.iteration, r.max_force_residual, r.max_moment_residual,
               r.stress_error, s.contacts, s.sliding, s.slip_margin_min, s.stick_margin_max,
               s.rattlers, s.dofs);
  // Where the largest residuals sit (docs/solvers.md, "Known limits").
  if (s.worst_force.grain < 0) return;
  std::fputs("  largest: ", stderr);
  trace_worst("|F| on", s.worst_force);
  if (s.worst_moment.grain >= 0) {
    std::fputs(", ", stderr);
    trace_worst("|M| on", s.worst_moment);
  }
  std::fputc('\n', stderr);
}

void attach_progress(DemOptions& dem, std::shared_ptr<std::unique_ptr<ProgressPrinter>> slot) {
  dem.progress = [slot](const DemProgress& p) {
    if (*slot) (**slot)(p);
  };
  dem.progress_seconds = ProgressPrinter(true, "").interval_seconds();
  dem.interrupted = interrupted;
}

}  // namespace granpack::cli
