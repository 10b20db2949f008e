// granpack: equilibrium states of frictional sphere packings under controlled pressure.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "model/errors.hpp"
#include "option_checks.hpp"
#include "progress.hpp"

namespace {

// Every error ends here: "granpack: error: MESSAGE" on stderr, and with --json one object
// {"error": MESSAGE, "termination": TERMINATION} on stdout (docs/cli.md, exit statuses).
int report_error(bool json, const std::string& termination, const std::string& message) {
  std::fprintf(stderr, "granpack: error: %s\n", message.c_str());
  if (json) std::cout << nlohmann::json{{"error", message}, {"termination", termination}}.dump(2) << std::endl;
  return granpack::cli::kExitError;
}

bool json_requested(int argc, char** argv) {
  for (int k = 1; k < argc; ++k)
    if (std::strcmp(argv[k], "--json") == 0) return true;
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace granpack::cli;
  CLI::App app{
      "granpack: equilibrium states of frictional sphere packings in a stress-controlled "
      "periodic cell (Hertz-Mindlin contacts, Agnolin & Roux 2007). SI units in and out."};
  app.require_subcommand(1);
  std::map<CLI::App*, Command> commands;
  for (auto add : {add_prepare, add_relax, add_analyze, add_cycle, add_ensemble, add_aggregate,
                    add_convert, add_predict, add_export_lammps, add_moduli}) {
    const std::size_t before = app.get_subcommands({}).size();
    Command run = add(app);
    commands[app.get_subcommands({})[before]] = run;
  }
  install_number_checks(app);
  const bool json = json_requested(argc, argv);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return report_error(json, "usage_error",
                        std::string(e.what()) + " (see granpack --help, or SUBCOMMAND --help)");
  }
  install_interrupt_handler();
  try {
    for (auto& [sub, run] : commands)
      if (sub->parsed()) return run();
  } catch (const RunFailure& e) {
    return report_error(json, e.termination, e.what());
  } catch (const granpack::InputError& e) {
    return report_error(json, "input_error", e.what());
  } catch (const std::exception& e) {
    return report_error(json, "internal_error", std::string("internal error: ") + e.what());
  }
  return kExitError;
}
