// granpack: equilibrium states of frictional sphere packings under controlled pressure.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <map>

#include "commands.hpp"
#include "model/errors.hpp"
#include "progress.hpp"

int main(int argc, char** argv) {
  using namespace granpack::cli;
  CLI::App app{
      "granpack: equilibrium states of frictional sphere packings in a stress-controlled "
      "periodic cell (Hertz-Mindlin contacts, Agnolin & Roux 2007). SI units in and out."};
  app.require_subcommand(1);
  std::map<CLI::App*, Command> commands;
  for (auto add : {add_prepare, add_relax, add_analyze, add_cycle, add_ensemble, add_aggregate,
                    add_convert, add_predict, add_moduli}) {
    const std::size_t before = app.get_subcommands({}).size();
    Command run = add(app);
    commands[app.get_subcommands({})[before]] = run;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  install_interrupt_handler();
  try {
    for (auto& [sub, run] : commands)
      if (sub->parsed()) return run();
  } catch (const granpack::InputError& e) {
    std::fprintf(stderr, "granpack: error: %s\n", e.what());
    return kExitError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granpack: internal error: %s\n", e.what());
    return kExitError;
  }
  return kExitError;
}
