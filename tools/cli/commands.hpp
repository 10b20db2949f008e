#pragma once
// Sub-commands of the granpack CLI. Each registers its options on the app and returns
// the function that runs it; errors are exceptions, caught once in main().
#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>

namespace granpack::cli {

// Exit statuses: 0 done, 1 error, 3 equilibrium not reached (output written anyway),
// 130 interrupted (output written anyway).
constexpr int kExitOk = 0, kExitError = 1, kExitNotConverged = 3, kExitInterrupted = 130;

using Command = std::function<int()>;

// A run that ended without a result to write (a numerical failure: the output keeps its
// last good state). main() prints "granpack: error: MESSAGE", with --json also
// {"error": MESSAGE, "termination": TERMINATION}, and exits 1.
class RunFailure : public std::runtime_error {
 public:
  RunFailure(std::string termination_name, const std::string& message)
      : std::runtime_error(message), termination(std::move(termination_name)) {}
  const std::string termination;
};
Command add_relax(CLI::App& app);
Command add_analyze(CLI::App& app);
Command add_prepare(CLI::App& app);
Command add_cycle(CLI::App& app);
Command add_ensemble(CLI::App& app);
Command add_aggregate(CLI::App& app);
Command add_convert(CLI::App& app);
Command add_predict(CLI::App& app);
Command add_export_lammps(CLI::App& app);
Command add_moduli(CLI::App& app);

}  // namespace granpack::cli
