// granpack relax: bring a state to equilibrium at pressure P with the chosen back-end
// (solvers/relax): DEM, Newton, DEM then Newton (auto), or an enthalpy minimiser (mu = 0).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "field_options.hpp"
#include "io/state_io.hpp"
#include "model/errors.hpp"
#include "progress.hpp"
#include "protocol/preparation.hpp"
#include "quasistatic/backbone_stiffness.hpp"
#include "quasistatic/stiffness_checker.hpp"
#include "relax/relaxer.hpp"
#include "shared_options.hpp"

namespace granpack::cli {

namespace {

struct RelaxArgs {
  std::string input, output;
  double pressure = 0.0;
  double mu = -1.0;  // < 0: keep the state's
  double elastic_limit = 0.0;  // > 0: Material::max_shear_stress for the warning
  double dilate = 0.0, agitate = 0.0;  // applied to the input first (0: not)
  std::uint64_t seed = 1;
  bool json = false, quiet = false, newton_log = false, check_stiffness = false;
  RelaxOptions relax;
};

// Directions of --check-stiffness besides the three cell columns.
constexpr int kCheckDirections = 4;

// --check-stiffness: the assembled stiffness of the final state's backbone against
// central finite differences of its generalised forces (stiffness_checker.hpp).
StiffnessCheckReport check_stiffness(const Packing& state, double pressure) {
  Packing p = state;
  NetworkModel model(p, pressure, NewtonOptions{}.skin);
  prepare_backbone(model, p, 0.0);
  return StiffnessChecker().check(model, p, model.stiffness(), kCheckDirections);
}

nlohmann::json to_json(const StiffnessCheckReport& c) {
  nlohmann::json probes = nlohmann::json::array();
  for (const StiffnessProbe& q : c.probes)
    probes.push_back({{"relative_error", q.relative_error},
                      {"translations", q.translation_error},
                      {"rotations", q.rotation_error},
                      {"cell", q.cell_error}});
  return {{"dofs", c.dofs}, {"max_relative_error", c.max_relative_error}, {"probes", probes}};
}

void print_stiffness_check(const StiffnessCheckReport& c) {
  std::printf("stiffness check: %d unknowns, %zu directions (%d random, 3 cell columns): "
              "max |K~ d - fd| / |K~ d| = %.2e\n",
              c.dofs, c.probes.size(), kCheckDirections, c.max_relative_error);
  for (std::size_t k = 0; k < c.probes.size(); ++k)
    std::printf("  direction %zu: %.2e (translations %.2e, rotations %.2e, cell %.2e)\n", k,
                c.probes[k].relative_error, c.probes[k].translation_error,
                c.probes[k].rotation_error, c.probes[k].cell_error);
}


constexpr const char* kRelaxHelp =
    "Relax a state to mechanical equilibrium at pressure P: damped dynamics of the grains "
    "and the stress-controlled cell (dem), sparse Newton on the contact network (newton), "
    "DEM until the network is settled then Newton (auto), or, for mu = 0, enthalpy "
    "minimisation (lbfgs, fire). Writes OUT in every case; exits 3 if equilibrium was not "
    "reached, 130 if interrupted.";

// What a user needs first (the state, P, OUT, the back-end and the criteria), then the
// preparation of the input, then the back-ends' groups.
void add_relax_options(CLI::App* sub, RelaxArgs& a) {
  sub->add_option("input", a.input, "State file (.gps native, .xyz extended XYZ, .data LAMMPS "
                  "data, .dump LAMMPS dump)")
      ->required()->check(CLI::ExistingFile);
  sub->add_option("--pressure,-p", a.pressure, "Target pressure P, Pa")
      ->required()->check(CLI::PositiveNumber);
  sub->add_option("-o,--output", a.output, "Output state file (.gps, .xyz, .data or .dump; "
                  "only .gps keeps the contact history)")->required();
  add_fields(sub, a.relax);  // --solver
  add_dem_options(sub, a.relax.dem, 1e-3);  // --tol-force, --tol-energy, --imax; DEM tuning
  sub->add_flag("--json", a.json, "Print the result as JSON");
  sub->add_flag("--quiet,-q", a.quiet, "No progress lines on stderr");
  sub->add_option("--mu", a.mu, "Friction coefficient for this run (default: the state's)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--elastic-limit", a.elastic_limit,
                  "The grains' elastic limit, the largest shear stress tau_max (paper eq. 9) "
                  "they carry, Pa (default: glass, 1e9); past it relax warns")
      ->check(CLI::PositiveNumber)->group(kDiagnostics);
  sub->add_option("--checkpoint-seconds", a.relax.dem.checkpoint_seconds,
                  "Wall time between checkpoints: OUT is rewritten with the current state "
                  "of the DEM stage (.gps keeps velocities and contact history; relax OUT "
                  "goes on from there after a crash or a kill)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  const char* g = kPreparation;
  sub->add_option("--dilate", a.dilate,
                  "Before relaxing, dilate the state homogeneously: cell lengths and positions "
                  "times (1 + this), every contact opened (protocol C's tap, on any state); "
                  "not applied to a checkpoint: to resume, run relax on OUT without it")
      ->check(CLI::Range(0.0, 0.2))->group(g);
  sub->add_option("--agitate", a.agitate,
                  "With --dilate: random velocities of this rms speed, in sqrt(a^3 P/m) "
                  "(Gaussian, zero total momentum; 0: at rest)")
      ->capture_default_str()->check(CLI::Range(0.0, 1e4))->group(g);
  sub->add_option("--seed", a.seed, "Random seed of --agitate")->capture_default_str()->group(g);
  add_quasistatic_options(sub, a.relax.newton, a.relax.automatic, a.relax.minimize);
  sub->add_flag("--newton-log", a.newton_log, "Trace every Newton iteration on stderr")
      ->group(kDiagnostics);
  sub->add_flag("--check-stiffness", a.check_stiffness,
                "After relaxing, check the assembled stiffness of the final state's backbone "
                "against central finite differences of its forces, along 4 random directions "
                "and the 3 cell strains (relative errors of ~1e-7 and below are the "
                "differences' own truncation and round-off)")
      ->group(kDiagnostics);
}

// The input state, with --mu and --dilate/--agitate applied.
Packing read_input(const RelaxArgs& a) {
  Packing p = read_state(a.input);
  if (a.mu >= 0.0) p.material.friction = a.mu;
  if (a.elastic_limit > 0.0) p.material.max_shear_stress = a.elastic_limit;
  if (a.agitate > 0.0 && a.dilate <= 0.0)
    throw InputError("relax: --agitate needs --dilate (the grains are shaken in a dilated cell)");
  if (a.dilate > 0.0) dilate_and_agitate(p, a.dilate, a.agitate, a.pressure, a.seed);
  return p;
}

void print_relax_json(const StateReport& r, const RelaxSummary& s, double wall,
                      const StiffnessCheckReport* stiffness) {
  nlohmann::json j = to_json(r);
  j["solver"] = to_string(s.solver);
  SolveCost::for_each_count(s, [&j](const char* name, long count) { j[name] = count; });
  j["stagnated_solves"] = s.stagnated_solves;
  j["dem_rebuilds"] = s.dem_rebuilds;
  j["dem_simulated_time"] = s.dem_simulated_time;
  j["minimizer_steps"] = s.minimizer_steps;
  j["steps"] = s.dem_steps;
  j["min_stress_ratio"] = std::isnan(s.min_stress_ratio) ? nlohmann::json() : nlohmann::json(s.min_stress_ratio);
  j["solver_seconds"] = s.wall_seconds;
  j["seconds"] = {{"dem", s.dem_seconds},
                  {"newton", s.newton_seconds},
                  {"newton_assembly", s.assembly_seconds},
                  {"newton_linear_solves", s.linear_seconds},
                  {"newton_factorizations", s.factorization_seconds}};
  j["wall_seconds"] = wall;
  j["termination"] = to_string(s.termination);
  j["message"] = s.message;
  if (stiffness) j["stiffness_check"] = to_json(*stiffness);
  std::cout << j.dump(2) << std::endl;
}

void print_relax_text(const StateReport& r, const RelaxSummary& s, double wall,
                      const StiffnessCheckReport* stiffness) {
  std::cout << format_report(r);
  std::printf("solver: %s, %s (%s)\n", to_string(s.solver).c_str(),
              to_string(s.termination).c_str(), s.message.c_str());
  std::printf("cost: %ld DEM steps, %ld FIRE steps, %ld iterations, %ld factorizations, %.3f s\n",
              s.dem_steps, s.minimizer_steps, s.iterations, s.factorizations, s.wall_seconds);
  if (s.newton_attempts > 0)
    std::printf("time: DEM %.3f s, Newton %.3f s (assembly %.3f s, linear solves %.3f s, of which "
                "factorisations %.3f s)\n",
                s.dem_seconds, s.newton_seconds, s.assembly_seconds, s.linear_seconds,
                s.factorization_seconds);
  if (!std::isnan(s.min_stress_ratio))
    std::printf("least mean static stress on the way: %.3g P%s\n", s.min_stress_ratio,
                s.min_stress_ratio < 1e-2 ? " (the network collapsed and jammed again)" : "");
  std::printf("wall time: %.3f s\n", wall);
  if (stiffness) print_stiffness_check(*stiffness);
}

}  // namespace

Command add_relax(CLI::App& app) {
  auto args = std::make_shared<RelaxArgs>();
  add_relax_options(app.add_subcommand("relax", kRelaxHelp), *args);
  return [args]() {
    const auto t0 = std::chrono::steady_clock::now();
    Packing p = read_input(*args);
    RelaxOptions o = args->relax;
    share_newton_target(o.newton, o.minimize);
    o.target.pressure = args->pressure;
    o.target.criteria = o.dem.criteria;  // --tol-force, --tol-energy (add_dem_options)
    o.target.interrupted = interrupted;
    ProgressPrinter printer(args->quiet, "relax");
    const bool newton_log = args->newton_log;
    o.target.on_iteration = [&printer, newton_log](const IterationSummary& it) {
      if (it.source != IterationSource::Newton) printer(it);
      else if (newton_log) trace_newton(it);
    };
    o.dem.progress_seconds = printer.interval_seconds();
    o.minimize.progress_seconds = printer.interval_seconds();
    const std::string out = args->output;
    o.dem.checkpoint = [out](const Packing& state, long) { write_state(state, out); };
    const RelaxSummary s = relax(p, o);
    if (s.termination == Termination::NumericalFailure)  // OUT keeps its last good state
      throw RunFailure(to_string(s.termination), "relax: " + s.message + "; " + args->output +
                                                     " not written (it keeps what it held)");
    write_state(p, args->output);
    const StateReport r = analyze_state(p, o.target.pressure, {}, &s.residual);
    const std::string overload = elastic_limit_warning(p, r.contact_stress);
    if (!overload.empty()) std::fprintf(stderr, "granpack: warning: %s\n", overload.c_str());
    StiffnessCheckReport stiffness;
    if (args->check_stiffness) stiffness = check_stiffness(p, o.target.pressure);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const StiffnessCheckReport* check = args->check_stiffness ? &stiffness : nullptr;
    if (args->json)
      print_relax_json(r, s, wall, check);
    else
      print_relax_text(r, s, wall, check);
    if (s.termination == Termination::Interrupted) return kExitInterrupted;
    return s.equilibrium() ? kExitOk : kExitNotConverged;
  };
}

}  // namespace granpack::cli
