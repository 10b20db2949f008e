#pragma once
// Options and output shared by the sub-commands.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "analysis/state_report.hpp"
#include "dem/dem_options.hpp"
#include "relax/relaxer.hpp"

namespace granpack::cli {

// The equilibrium criteria (--tol-force, --tol-energy) and DEM's fields (--imax, the
// "DEM tuning" group) into `dem`, from their field lists; `skip`: DEM fields the command
// sets itself (cycle: imax and imax_contraction, per level).
void add_dem_options(CLI::App* sub, DemOptions& dem, double default_imax,
                     const std::vector<std::string>& skip = {});

// The quasistatic back-ends' fields of `relax`, `cycle` and `ensemble` (docs/cli.md): the
// "Newton tuning", "Auto strategy" and "Minimizer tuning" groups.
void add_quasistatic_options(CLI::App* sub, NewtonOptions& newton, AutoOptions& automatic,
                             MinimizeOptions& minimize);
// After parsing: the minimisers' target is Newton's (--newton-tol).
void share_newton_target(const NewtonOptions& newton, MinimizeOptions& minimize);

// The command-line words that give these options again (ensemble's worker processes).
std::vector<std::string> quasistatic_words(const NewtonOptions& newton,
                                           const AutoOptions& automatic,
                                           const MinimizeOptions& minimize);

// --checkpoint-seconds: how often a long preparation writes its state and record.
void add_checkpoint_option(CLI::App* sub, DemOptions& dem);

// Prints the state report (and the solver's cost) as text, or as one JSON object with
// the keys of docs/cli.md, on stdout.
void print_result(const StateReport& report, const DemSummary* summary, bool json,
                  double wall_seconds);

}  // namespace granpack::cli
