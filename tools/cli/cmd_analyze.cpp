// granpack analyze: measure a state (section II.C-D quantities and residuals).
#include <chrono>
#include <memory>

#include "commands.hpp"
#include "io/state_io.hpp"
#include "shared_options.hpp"

namespace granpack::cli {

namespace {
struct AnalyzeArgs {
  std::string input;
  double pressure = 0.0;
  bool json = false;
  AnalysisOptions analysis;
};
}  // namespace

Command add_analyze(CLI::App& app) {
  auto args = std::make_shared<AnalyzeArgs>();
  CLI::App* sub = app.add_subcommand(
      "analyze",
      "Measure a state: Phi, z, z*, x0 (rattlers), Z(2), M1, M2, stress and the "
      "equilibrium residuals of its elastic contact forces.");
  sub->add_option("input", args->input, "State file (.gps native, .xyz extended XYZ)")
      ->required()->check(CLI::ExistingFile);
  sub->add_option("--pressure,-p", args->pressure,
                  "Reference P of the equilibrium test, Pa (default: the state's target "
                  "pressure, else its mean stress)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--tol-force", args->analysis.criteria.tol_force, "eps_F of the test")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--tol-energy", args->analysis.criteria.tol_energy, "eps_E of the test")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_flag("--json", args->json, "Print the result as JSON");
  return [args]() {
    const auto t0 = std::chrono::steady_clock::now();
    const Packing p = read_state(args->input);
    const StateReport r = analyze_state(p, args->pressure, args->analysis);
    print_result(r, nullptr, args->json,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return kExitOk;
  };
}

}  // namespace granpack::cli
