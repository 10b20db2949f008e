#include "progress.hpp"

#include <unistd.h>

#include <csignal>
#include <cstdio>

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

void ProgressPrinter::operator()(const DemProgress& p) {
  if (quiet_) return;
  char line[256];
  std::snprintf(line, sizeof line,
                "%s step %ld  t %.4g  P %.4g Pa  phi %.5f  z %.3f  |F| %.2e  |M| %.2e  "
                "dsigma %.2e  Ek %.2e",
                label_.c_str(), p.step, p.time, p.mean_stress, p.solid_fraction, p.coordination,
                p.residual.max_force_residual, p.residual.max_moment_residual,
                p.residual.stress_error, p.residual.kinetic_energy);
  if (tty_) {
    std::fprintf(stderr, "\r\033[K%s", line);
    live_line_open_ = true;
  } else {
    std::fprintf(stderr, "%s\n", line);
  }
  std::fflush(stderr);
}

void attach_progress(DemOptions& dem, std::shared_ptr<std::unique_ptr<ProgressPrinter>> slot) {
  dem.progress = [slot](const DemProgress& p) {
    if (*slot) (**slot)(p);
  };
  dem.progress_seconds = ProgressPrinter(true, "").interval_seconds();
  dem.interrupted = interrupted;
}

}  // namespace granpack::cli
