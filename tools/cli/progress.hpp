#pragma once
// Progress of long runs on stderr: a live line on a terminal, a plain line every few
// seconds otherwise (logs, CI), nothing with --quiet. The solvers hand IterationSummary
// (solvers/common/iteration_summary.hpp); this is where it becomes text.
#include <memory>
#include <string>

#include "common/iteration_summary.hpp"
#include "dem/dem_options.hpp"

namespace granpack::cli {

class ProgressPrinter {
 public:
  ProgressPrinter(bool quiet, std::string label);
  ~ProgressPrinter();  // ends a live line
  // A DEM or minimiser report as the live line; Newton's iterates are for trace_newton.
  void operator()(const IterationSummary& s);
  void operator()(const DemProgress& p);
  double interval_seconds() const { return tty_ ? 0.5 : 5.0; }

 private:
  bool quiet_, tty_;
  bool live_line_open_ = false;
  std::string label_;
};

// --newton-log: one Newton iterate on stderr: residuals, contacts and statuses, the
// grains with the largest residuals, and the step that led there.
void trace_newton(const IterationSummary& s);

// Points dem's progress and interrupt hooks at a printer slot that the caller swaps per
// stage (cycle levels): progress goes to *slot when it holds a printer.
void attach_progress(DemOptions& dem, std::shared_ptr<std::unique_ptr<ProgressPrinter>> slot);

// SIGINT / SIGTERM set a flag the solvers poll, so an interrupted run still writes its
// output. interrupted() reads it.
void install_interrupt_handler();
bool interrupted();

}  // namespace granpack::cli
