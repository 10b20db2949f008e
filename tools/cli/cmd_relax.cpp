// granpack relax: bring a state to equilibrium at pressure P with the chosen back-end
// (solvers/relax): DEM, Newton, DEM then Newton (auto), or an enthalpy minimiser (mu = 0).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "io/state_io.hpp"
#include "model/errors.hpp"
#include "newton/sparse_solver.hpp"
#include "progress.hpp"
#include "relax/relaxer.hpp"
#include "shared_options.hpp"

namespace granpack::cli {

namespace {
struct RelaxArgs {
  std::string input, output;
  double pressure = 0.0;
  double mu = -1.0;  // < 0: keep the state's
  bool json = false, quiet = false, newton_log = false;
  std::string solver = "dem";
  std::string linear_solver = "auto";
  std::string preconditioner = "slip-free";
  RelaxOptions relax;
};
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
  sub->add_option("--solver", args->solver,
                  "Back-end: dem, newton, auto (DEM to --switch-tol, for mu = 0 then L-BFGS/FIRE to "
                  "--auto-minimizer-tol, then Newton; back to DEM if Newton fails), lbfgs or fire "
                  "(mu = 0 only)")
      ->capture_default_str()
      ->check(CLI::IsMember({"dem", "newton", "auto", "lbfgs", "fire"}));
  sub->add_option("--newton-tol", args->relax.newton.tol_force,
                  "Newton/minimiser target: force < tol P a^2, moment < tol P a^3, "
                  "|sigma_aa - P|/P < tol")
      ->capture_default_str()->check(CLI::Range(1e-300, 1.0));
  sub->add_option("--linear-solver", args->linear_solver,
                  "Newton's sparse solver: auto (mu = 0: CHOLMOD; mu > 0: GMRES preconditioned "
                  "by a CHOLMOD factor, see --preconditioner, UMFPACK if GMRES fails), cholmod, "
                  "umfpack, eigen-ldlt, eigen-lu")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "cholmod", "umfpack", "eigen-ldlt", "eigen-lu"}));
  sub->add_flag("--newton-unsettled", args->relax.newton.allow_unsettled_start,
                "Newton, mu = 0: iterate with shifted (modified-Newton) steps even when the start has "
                "negative curvature, instead of declining at once (auto then uses L-BFGS/FIRE/DEM)");
  sub->add_flag_callback(
      "--exact-linear-solves",
      [args] {
        args->relax.newton.inexact = false;
        args->relax.newton.reuse_factors = false;
      },
      "Newton, mu > 0: solve every GMRES system to 1e-10 with a fresh preconditioner factor, "
      "instead of the inexact-Newton forcing terms and the reused factor (same result, for "
      "comparison: more Krylov iterations and factorisations)");
  sub->add_option("--preconditioner", args->preconditioner,
                  "Newton, mu > 0: the matrix whose symmetric part CHOLMOD factorises as GMRES "
                  "preconditioner: slip-free (the stiffness without the sliding contacts' coupling "
                  "mu K_N t n^T of the tangential force to the normal displacement), sym (the "
                  "stiffness itself: indefinite where contacts slide) or completed (the stiffness "
                  "plus (mu/2)^2 K_N t t^T per sliding contact: positive semidefinite blocks). "
                  "Only with --linear-solver auto")
      ->capture_default_str()->check(CLI::IsMember({"slip-free", "sym", "completed"}));
  sub->add_option("--preconditioner-refresh", args->relax.newton.refresh_krylov_iterations,
                  "Newton, mu > 0: a GMRES solve with the reused preconditioner factor that needs "
                  "more iterations than this makes the next solve factorise afresh (0: never; see "
                  "docs/solvers.md)")
      ->capture_default_str();
  sub->add_flag("!--double-precision-preconditioner", args->relax.newton.single_precision_preconditioner,
                "Newton, mu > 0: factorise and apply GMRES's preconditioner in double precision (CHOLMOD) "
                "instead of single (same result to the tolerance; for comparison)");
  sub->add_option("--newton-divergence", args->relax.newton.divergence_ratio,
                  "Newton: an attempt whose force residual exceeds this times its value at the "
                  "increment's start (at least --newton-tol and 100x the round-off floor), from the "
                  "2nd iteration, is not settled at once (auto hands back to DEM); > 1, or 0: never")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& v) {
            char* end = nullptr;
            const double x = std::strtod(v.c_str(), &end);
            if (end == v.c_str() || *end != '\0') return std::string("not a number: " + v);
            return x == 0.0 || x > 1.0 ? std::string() : std::string("must be 0 or greater than 1");
          },
          "0 or > 1"));
  sub->add_option("--newton-backbone-threshold", args->relax.newton.backbone_threshold,
                  "Newton: a contact counts for the backbone (the grains that are unknowns) when its "
                  "normal force exceeds this fraction of the mean (the analyses' z* and x0 use "
                  "1e-4); grains below it on every contact are rattlers, moved out of contact. 0: "
                  "every touching contact counts (see docs/solvers.md)")
      ->capture_default_str()->check(CLI::Range(0.0, 0.999));
  sub->add_option("--increments-per-decade", args->relax.newton.increments_per_decade,
                  "Newton: pressure increments per decade of P change (friction is incremental)")
      ->capture_default_str()->check(CLI::Range(1e-3, 1000.0));
  sub->add_option("--switch-tol", args->relax.automatic.switch_tol_force,
                  "auto: DEM runs until force, moment and stress residuals are below this, "
                  "then Newton takes over")
      ->capture_default_str()->check(CLI::Range(1e-300, 0.999));
  sub->add_option("--switch-tol-energy", args->relax.automatic.switch_tol_energy,
                  "auto: and the kinetic energy per grain is below this, in P a^3")
      ->capture_default_str()->check(CLI::Range(1e-300, 0.999));
  sub->add_option("--auto-attempt-iterations", args->relax.automatic.attempt_iterations,
                  "auto: Newton iterations (per increment) allowed to each attempt but the last (the "
                  "last has 60); an attempt that needs more hands back to DEM")
      ->capture_default_str()->check(CLI::Range(1, 1000000));
  sub->add_option("--auto-minimizer-tol", args->relax.automatic.minimizer_tol,
                  "auto, mu = 0: L-BFGS (FIRE if it fails) finishes the rearrangement to this force residual "
                  "before Newton (0: straight from DEM to Newton)")
      ->capture_default_str()->check(CLI::Range(0.0, 0.999));
  sub->add_flag("!--auto-dem-first", args->relax.automatic.minimizer_first,
                "auto, mu = 0: start with DEM to --switch-tol as with friction, instead of L-BFGS "
                "straight from the input state (then FIRE, then Newton)");
  sub->add_option("--max-seconds", args->relax.minimize.max_seconds,
                  "lbfgs/fire: wall-time budget, s (0: none)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_flag("--newton-log", args->newton_log, "Trace every Newton iteration on stderr");
  sub->add_flag("--json", args->json, "Print the result as JSON");
  sub->add_flag("--quiet,-q", args->quiet, "No progress lines on stderr");
  add_dem_options(sub, args->relax.dem, 1e-3);

  return [args]() {
    const auto t0 = std::chrono::steady_clock::now();
    Packing p = read_state(args->input);
    if (args->mu >= 0.0) p.material.friction = args->mu;
    RelaxOptions o = args->relax;
    o.solver = solver_kind_from_string(args->solver);
    o.newton.linear_solver = linear_solver_from_string(args->linear_solver);
    o.newton.preconditioner = args->preconditioner == "slip-free"   ? PreconditionerMatrix::SlipFree
                              : args->preconditioner == "completed" ? PreconditionerMatrix::Completed
                                                                    : PreconditionerMatrix::Stiffness;
    o.minimize.tol_force = o.newton.tol_force;
    o.dem.pressure = args->pressure;
    ProgressPrinter printer(args->quiet, "relax");
    o.dem.progress = [&printer](const DemProgress& pr) { printer(pr); };
    o.dem.progress_seconds = printer.interval_seconds();
    o.dem.interrupted = interrupted;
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
      std::printf("wall time: %.3f s\n", wall);
    }
    if (s.termination == Termination::Interrupted) return kExitInterrupted;
    return s.equilibrium() ? kExitOk : kExitNotConverged;
  };
}

}  // namespace granpack::cli
