// granpack relax: bring a state to equilibrium at pressure P with DEM.
#include <chrono>
#include <memory>

#include "commands.hpp"
#include "dem/dem_solver.hpp"
#include "io/state_io.hpp"
#include "model/errors.hpp"
#include "progress.hpp"
#include "shared_options.hpp"

namespace granpack::cli {

namespace {
struct RelaxArgs {
  std::string input, output;
  double pressure = 0.0;
  double mu = -1.0;  // < 0: keep the state's
  bool json = false, quiet = false;
  DemOptions dem;
};
}  // namespace

Command add_relax(CLI::App& app) {
  auto args = std::make_shared<RelaxArgs>();
  CLI::App* sub = app.add_subcommand(
      "relax",
      "Relax a state to mechanical equilibrium at pressure P with damped dynamics of the "
      "grains and the stress-controlled cell. Writes OUT in every case; exits 3 if "
      "equilibrium was not reached within the step budget, 130 if interrupted.");
  sub->add_option("input", args->input, "State file (.gps native, .xyz extended XYZ)")
      ->required()->check(CLI::ExistingFile);
  sub->add_option("--pressure,-p", args->pressure, "Target pressure P, Pa")
      ->required()->check(CLI::PositiveNumber);
  sub->add_option("--mu", args->mu, "Friction coefficient for this run (default: the state's)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("-o,--output", args->output, "Output state file (.gps or .xyz)")->required();
  sub->add_flag("--json", args->json, "Print the result as JSON");
  sub->add_flag("--quiet,-q", args->quiet, "No progress lines on stderr");
  add_dem_options(sub, args->dem, 1e-3);

  return [args]() {
    const auto t0 = std::chrono::steady_clock::now();
    Packing p = read_state(args->input);
    if (args->mu >= 0.0) p.material.friction = args->mu;
    DemOptions dem = args->dem;
    dem.pressure = args->pressure;
    ProgressPrinter printer(args->quiet, "relax");
    dem.progress = [&printer](const DemProgress& pr) { printer(pr); };
    dem.progress_seconds = printer.interval_seconds();
    dem.interrupted = interrupted;
    DemSolver solver(dem);
    const DemSummary s = solver.run(p);
    write_state(p, args->output);
    const StateReport r = analyze_state(p, dem.pressure, {}, &s.residual);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    print_result(r, &s, args->json, wall);
    if (s.termination == Termination::Interrupted) return kExitInterrupted;
    return s.equilibrium() ? kExitOk : kExitNotConverged;
  };
}

}  // namespace granpack::cli
