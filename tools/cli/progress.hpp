#pragma once
// Progress of long runs on stderr: a live line on a terminal, a plain line every few
// seconds otherwise (logs, CI), nothing with --quiet.
#include <string>

#include "dem/dem_options.hpp"

namespace granpack::cli {

class ProgressPrinter {
 public:
  ProgressPrinter(bool quiet, std::string label);
  ~ProgressPrinter();  // ends a live line
  void operator()(const DemProgress& p);
  double interval_seconds() const { return tty_ ? 0.5 : 5.0; }

 private:
  bool quiet_, tty_;
  bool live_line_open_ = false;
  std::string label_;
};

// SIGINT / SIGTERM set a flag the solvers poll, so an interrupted run still writes its
// output. interrupted() reads it.
void install_interrupt_handler();
bool interrupted();

}  // namespace granpack::cli
