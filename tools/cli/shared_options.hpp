#pragma once
// Options and output shared by the sub-commands.
#include <CLI/CLI.hpp>
#include <string>

#include "analysis/state_report.hpp"
#include "dem/dem_options.hpp"

namespace granpack::cli {

// --tol-force, --tol-energy, --imax, --max-steps, --dt-fraction, --skin, --cell-mass,
// --cell-damping into `dem` (defaults from the paper).
void add_dem_options(CLI::App* sub, DemOptions& dem, double default_imax);

// --checkpoint-seconds: how often a long preparation writes its state and record.
void add_checkpoint_option(CLI::App* sub, DemOptions& dem);

// Prints the state report (and the solver's cost) as text, or as one JSON object with
// the keys of docs/cli.md, on stdout.
void print_result(const StateReport& report, const DemSummary* summary, bool json,
                  double wall_seconds);

}  // namespace granpack::cli
