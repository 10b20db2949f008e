#pragma once
// Options and output shared by the sub-commands.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "analysis/state_report.hpp"
#include "dem/dem_options.hpp"
#include "relax/relaxer.hpp"

namespace granpack::cli {

// --tol-force, --tol-energy, --imax, --max-steps, --dt-fraction, --skin, --cell-mass,
// --cell-damping into `dem` (defaults from the paper).
void add_dem_options(CLI::App* sub, DemOptions& dem, double default_imax);

// The quasistatic back-ends' options of `relax` and `cycle` (docs/cli.md): --newton-tol,
// --linear-solver, --preconditioner and the other Newton tuning, auto's --switch-tol and
// attempts, the minimisers' --max-seconds. The two named choices are parsed afterwards
// (apply_quasistatic_args).
struct QuasistaticArgs {
  std::string linear_solver = "auto";
  std::string preconditioner = "slip-free";
};
void add_quasistatic_options(CLI::App* sub, NewtonOptions& newton, AutoOptions& automatic,
                             MinimizeOptions& minimize, QuasistaticArgs& args);
// After parsing: the named linear solver and preconditioner into `newton`; the
// minimisers' target is Newton's (--newton-tol).
void apply_quasistatic_args(const QuasistaticArgs& args, NewtonOptions& newton,
                            MinimizeOptions& minimize);
// v with 17 significant digits: read back, the same double (command lines of workers).
std::string exact_number(double v);

// The command-line words that give these options again (ensemble's worker processes).
std::vector<std::string> quasistatic_words(const NewtonOptions& newton,
                                           const AutoOptions& automatic,
                                           const MinimizeOptions& minimize,
                                           const QuasistaticArgs& args);

// --solver NAME: one of dem, newton, auto, lbfgs, fire (relax/relaxer.hpp), checked.
void add_solver_option(CLI::App* sub, std::string& solver, const std::string& help);

// --checkpoint-seconds: how often a long preparation writes its state and record.
void add_checkpoint_option(CLI::App* sub, DemOptions& dem);

// Prints the state report (and the solver's cost) as text, or as one JSON object with
// the keys of docs/cli.md, on stdout.
void print_result(const StateReport& report, const DemSummary* summary, bool json,
                  double wall_seconds);

}  // namespace granpack::cli
