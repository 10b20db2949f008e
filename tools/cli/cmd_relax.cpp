// granpack relax: bring a state to equilibrium at pressure P with the chosen back-end
// (solvers/relax): DEM, Newton, DEM then Newton (auto), or an enthalpy minimiser (mu = 0).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "io/state_io.hpp"
#include "model/errors.hpp"
#include "progress.hpp"
#include "protocol/preparation.hpp"
#include "moduli/fixed_strain.hpp"
#include "relax/relaxer.hpp"
#include "shared_options.hpp"

namespace granpack::cli {

namespace {
struct RelaxArgs {
  std::string input, output;
  double pressure = 0.0;
  double mu = -1.0;  // < 0: keep the state's
  double dilate = 0.0, agitate = 0.0;  // applied to the input first (0: not)
  std::uint64_t seed = 1;
  bool json = false, quiet = false, newton_log = false;
  std::string solver = "dem";
  std::vector<double> strain;  // --strain exx,eyy,ezz (empty: the stress-controlled cell)
  QuasistaticArgs quasistatic;
  RelaxOptions relax;
};
// relax --strain: the grains' equilibrium in the strained, fixed cell (moduli/fixed_strain.hpp).
int run_fixed_strain(const RelaxArgs& args, Packing& p) {
  if (args.solver != "newton")
    throw InputError("relax --strain: needs --solver newton (got '" + args.solver +
                     "'): the strained cell is held fixed and only Newton stops at the grains' equilibrium");
  FixedStrainOptions o;
  o.strain = Vec3(args.strain[0], args.strain[1], args.strain[2]);
  o.tol_force = args.relax.newton.tol_force;
  p.pressure = args.pressure;
  const FixedStrainSummary s = relax_fixed_strain(p, o);
  write_state(p, args.output);
  const StateReport r = analyze_state(p, args.pressure, {}, nullptr);
  if (args.json) {
    nlohmann::json j = to_json(r);
    j["strain"] = args.strain;
    j["iterations"] = s.iterations;
    j["force_residual"] = s.residual;
    j["converged"] = s.converged;
    std::cout << j.dump(2) << std::endl;
  } else {
    std::cout << format_report(r);
    std::printf("fixed strained cell: %s after %d Newton iterations, force residual %.3g P a^2\n",
                s.converged ? "converged" : "NOT converged", s.iterations, s.residual);
  }
  return s.converged ? kExitOk : kExitNotConverged;
}

}  // namespace

Command add_relax(CLI::App& app) {
  auto args = std::make_shared<RelaxArgs>();
  CLI::App* sub = app.add_subcommand(
      "relax",
      "Relax a state to mechanical equilibrium at pressure P: damped dynamics of the grains "
      "and the stress-controlled cell (dem), sparse Newton on the contact network (newton), "
      "DEM until the network is settled then Newton (auto), or, for mu = 0, enthalpy "
      "minimisation (lbfgs, fire). Writes OUT in every case; exits 3 if equilibrium was not "
      "reached, 130 if interrupted.");
  sub->add_option("input", args->input, "State file (.gps native, .xyz extended XYZ, .data LAMMPS data, .dump LAMMPS dump)")
      ->required()->check(CLI::ExistingFile);
  sub->add_option("--pressure,-p", args->pressure, "Target pressure P, Pa")
      ->required()->check(CLI::PositiveNumber);
  sub->add_option("--mu", args->mu, "Friction coefficient for this run (default: the state's)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("-o,--output", args->output, "Output state file (.gps, .xyz, .data or .dump; only .gps keeps the contact history)")->required();
  add_solver_option(sub, args->solver,
                  "Back-end: dem, newton, auto (DEM to --switch-tol, for mu = 0 then L-BFGS/FIRE to "
                  "--auto-minimizer-tol, then Newton; back to DEM if Newton fails), lbfgs or fire "
                  "(mu = 0 only)");
  add_quasistatic_options(sub, args->relax.newton, args->relax.automatic, args->relax.minimize,
                          args->quasistatic);
  sub->add_option("--dilate", args->dilate,
                  "Before relaxing, dilate the state homogeneously: cell lengths and positions "
                  "times (1 + this), every contact opened (protocol C's tap, on any state). "
                  "With a small --imax the cell then contracts at that strain-rate bound "
                  "until the grains jam again: an assembly from below at a bounded rate. "
                  "Not applied to a checkpoint: to resume, run relax on OUT without it")
      ->check(CLI::Range(0.0, 0.2));
  sub->add_option("--agitate", args->agitate,
                  "With --dilate: random velocities of this rms speed, in sqrt(a^3 P/m) "
                  "(Gaussian, zero total momentum; 0: at rest)")
      ->capture_default_str()->check(CLI::Range(0.0, 1e4));
  sub->add_option("--seed", args->seed, "Random seed of --agitate")->capture_default_str();
  sub->add_option("--checkpoint-seconds", args->relax.dem.checkpoint_seconds,
                  "Wall time between checkpoints: OUT is rewritten with the current state "
                  "of the DEM stage (.gps keeps velocities and contact history; relax OUT "
                  "goes on from there after a crash or a kill)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_flag("--newton-log", args->newton_log, "Trace every Newton iteration on stderr");
  sub->add_flag("--json", args->json, "Print the result as JSON");
  sub->add_flag("--quiet,-q", args->quiet, "No progress lines on stderr");
  sub->add_option("--strain", args->strain,
                  "exx,eyy,ezz: strain the cell (L_a -> (1 + e_a) L_a, grains affinely) and hold it "
                  "fixed while the grains relax (Newton on the grains, the history frozen at the "
                  "input; --solver newton only): the finite-difference check of `moduli`, and a "
                  "pure shear e,-e,0 at a fixed cell")
      ->delimiter(',')->expected(3);
  add_dem_options(sub, args->relax.dem, 1e-3);
  sub->add_option("--imax-contraction", args->relax.dem.inertia_max_contraction,
                  "Bound on I while the cell contracts, if > 0 (0: --imax both ways). An "
                  "unloading step whose network starts to fail needs the cell to contract: "
                  "a D state unloaded at --imax 1e-5 collapses, with --imax-contraction 1e-4 "
                  "it does not (docs/validation.md)")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));

  return [args]() {
    const auto t0 = std::chrono::steady_clock::now();
    Packing p = read_state(args->input);
    if (args->mu >= 0.0) p.material.friction = args->mu;
    if (!args->strain.empty()) return run_fixed_strain(*args, p);
    if (args->agitate > 0.0 && args->dilate <= 0.0)
      throw InputError("relax: --agitate needs --dilate (the grains are shaken in a dilated cell)");
    if (args->dilate > 0.0) dilate_and_agitate(p, args->dilate, args->agitate, args->pressure, args->seed);
    RelaxOptions o = args->relax;
    o.solver = solver_kind_from_string(args->solver);
    apply_quasistatic_args(args->quasistatic, o.newton, o.minimize);
    o.dem.pressure = args->pressure;
    ProgressPrinter printer(args->quiet, "relax");
    o.dem.progress = [&printer](const DemProgress& pr) { printer(pr); };
    o.dem.progress_seconds = printer.interval_seconds();
    o.dem.interrupted = interrupted;
    const std::string out = args->output;
    o.dem.checkpoint = [out](const Packing& state, long) { write_state(state, out); };
    const bool quiet = args->quiet;
    o.minimize.progress = [quiet](long it, double res) {
      if (!quiet) std::fprintf(stderr, "relax: %ld evaluations, force residual %.3g P a^2\n", it, res);
    };
    o.minimize.progress_seconds = printer.interval_seconds();
    if (args->newton_log)
      o.newton.log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
    const RelaxSummary s = relax(p, o);
    write_state(p, args->output);
    const StateReport r = analyze_state(p, o.dem.pressure, {}, &s.residual);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (args->json) {
      nlohmann::json j = to_json(r);
      j["solver"] = to_string(s.solver);
      j["iterations"] = s.iterations;
      j["factorizations"] = s.factorizations;
      j["krylov_iterations"] = s.krylov_iterations;
      j["stagnated_solves"] = s.stagnated_solves;
      j["dem_steps"] = s.dem_steps;
      j["dem_rebuilds"] = s.dem_rebuilds;
      j["dem_simulated_time"] = s.dem_simulated_time;
      j["minimizer_steps"] = s.minimizer_steps;
      j["steps"] = s.dem_steps;
      j["newton_attempts"] = s.newton_attempts;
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
      std::cout << j.dump(2) << std::endl;
    } else {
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
    }
    if (s.termination == Termination::Interrupted) return kExitInterrupted;
    return s.equilibrium() ? kExitOk : kExitNotConverged;
  };
}

}  // namespace granpack::cli
