#pragma once
// Checks every number given on the command line gets before CLI11's own validators:
// a floating-point option's text must be a finite number ("--pressure abc: abc is not a
// number", "--mu nan: nan is not a finite number"), and the validators' range messages
// print their bounds with %g ("must be > 0", "must be in [1e-06, 0.5]") instead of
// std::to_string's 309 digits.
#include <CLI/CLI.hpp>

namespace granpack::cli {

// Installs the checks on every option of `app` and of its subcommands (call after every
// option is registered, before parsing).
void install_number_checks(CLI::App& app);

}  // namespace granpack::cli
