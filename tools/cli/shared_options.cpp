#include "shared_options.hpp"

#include <cstdio>
#include <cstdlib>
#include <iostream>

namespace granpack::cli {

void add_dem_options(CLI::App* sub, DemOptions& dem, double default_imax) {
  dem.inertia_max = default_imax;
  sub->add_option("--tol-force", dem.criteria.tol_force,
                  "eps_F: equilibrium when every force component < eps_F P a^2, every "
                  "moment component < eps_F P a^3 and |sigma_aa - P|/P < eps_F")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--tol-energy", dem.criteria.tol_energy,
                  "eps_E: equilibrium needs a kinetic energy per grain < eps_E P a^3")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option_function<std::string>(
         "--criteria",
         [&dem](const std::string& s) { dem.criteria.mode = criteria_mode_from_string(s); },
         "Which loads the equilibrium test judges (docs/model.md): strict = the elastic "
         "forces and stress, the cell's affine motion counted as kinetic energy; paper = "
         "section III.A as written: the total forces (elastic + viscous), no affine term")
      ->default_str(to_string(dem.criteria.mode))
      ->check(CLI::IsMember({"strict", "paper"}));
  sub->add_option("--imax", dem.inertia_max,
                  "Bound on the inertia number I = eps_dot sqrt(m/(aP)) of the cell motion")
      ->capture_default_str()->check(CLI::Range(1e-12, 1.0));
  sub->add_option("--max-steps", dem.max_steps,
                  "DEM step budget; past it the run stops, writes its state and exits 3")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--dt-fraction", dem.time_step_fraction,
                  "Time step as a fraction of sqrt(m / K_N,max)")
      ->capture_default_str()->check(CLI::Range(1e-6, 0.5));
  sub->add_option("--skin", dem.skin, "Verlet skin, in mean diameters")
      ->capture_default_str()->check(CLI::Range(1e-6, 1.0));
  sub->add_option("--cell-mass", dem.cell_mass_factor,
                  "Cell mass M in units of the total grain mass")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--threads", dem.threads,
                  "Threads of the DEM force loop (0: one per core). The same count gives the "
                  "same bits on every run; another count changes the round-off (and so, over "
                  "a long chaotic trajectory, the state), hence the default 1")
      ->capture_default_str()->check(CLI::Range(0, 1024));
  sub->add_option("--cell-damping", dem.cell_damping,
                  "Cell damping, fraction of critical for the affine stiffness")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
}

void add_quasistatic_options(CLI::App* sub, NewtonOptions& newton, AutoOptions& automatic,
                             MinimizeOptions& minimize, QuasistaticArgs& args) {
  sub->add_option("--newton-tol", newton.tol_force,
                  "Newton/minimiser target: force < tol P a^2, moment < tol P a^3, "
                  "|sigma_aa - P|/P < tol")
      ->capture_default_str()->check(CLI::Range(1e-300, 1.0));
  sub->add_option("--linear-solver", args.linear_solver,
                  "Newton's sparse solver: auto (mu = 0: CHOLMOD; mu > 0: GMRES preconditioned "
                  "by a CHOLMOD factor, see --preconditioner, UMFPACK if GMRES fails), cholmod, "
                  "umfpack, eigen-ldlt, eigen-lu")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "cholmod", "umfpack", "eigen-ldlt", "eigen-lu"}));
  sub->add_flag("--newton-unsettled", newton.allow_unsettled_start,
                "Newton, mu = 0: iterate with shifted (modified-Newton) steps even when the start has "
                "negative curvature, instead of declining at once (auto then uses L-BFGS/FIRE/DEM)");
  sub->add_flag_callback(
      "--exact-linear-solves",
      [&newton] {
        newton.inexact = false;
        newton.reuse_factors = false;
      },
      "Newton, mu > 0: solve every GMRES system to 1e-10 with a fresh preconditioner factor, "
      "instead of the inexact-Newton forcing terms and the reused factor (same result, for "
      "comparison: more Krylov iterations and factorisations)");
  sub->add_option("--preconditioner", args.preconditioner,
                  "Newton, mu > 0: the matrix whose symmetric part CHOLMOD factorises as GMRES "
                  "preconditioner: slip-free (the stiffness without the sliding contacts' coupling "
                  "mu K_N t n^T of the tangential force to the normal displacement), sym (the "
                  "stiffness itself: indefinite where contacts slide) or completed (the stiffness "
                  "plus (mu/2)^2 K_N t t^T per sliding contact: positive semidefinite blocks). "
                  "Only with --linear-solver auto")
      ->capture_default_str()->check(CLI::IsMember({"slip-free", "sym", "completed"}));
  sub->add_option("--preconditioner-refresh", newton.refresh_krylov_iterations,
                  "Newton, mu > 0: a GMRES solve with the reused preconditioner factor that needs "
                  "more iterations than this makes the next solve factorise afresh (0: never; see "
                  "docs/solvers.md)")
      ->capture_default_str();
  sub->add_flag("!--double-precision-preconditioner", newton.single_precision_preconditioner,
                "Newton, mu > 0: factorise and apply GMRES's preconditioner in double precision (CHOLMOD) "
                "instead of single (same result to the tolerance; for comparison)");
  sub->add_option("--newton-divergence", newton.divergence_ratio,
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
  sub->add_option("--newton-backbone-threshold", newton.backbone_threshold,
                  "Newton: a contact counts for the backbone (the grains that are unknowns) when its "
                  "normal force exceeds this fraction of the mean (the analyses' z* and x0 use "
                  "1e-4); grains below it on every contact are rattlers, moved out of contact. 0: "
                  "every touching contact counts (see docs/solvers.md)")
      ->capture_default_str()->check(CLI::Range(0.0, 0.999));
  sub->add_option("--newton-rotation-bound", newton.rotation_step_bound,
                  "Newton, mu > 0: step bound on rotations, |a theta| <= this x the mean overlap "
                  "(translations: 1 x); a grain whose contacts all slide rotates freely (see "
                  "docs/solvers.md)")
      ->capture_default_str()->check(CLI::Range(1.0, 1e300));
  sub->add_option("--increments-per-decade", newton.increments_per_decade,
                  "Newton: pressure increments per decade of P change (friction is incremental)")
      ->capture_default_str()->check(CLI::Range(1e-3, 1000.0));
  sub->add_option("--switch-tol", automatic.switch_tol_force,
                  "auto: DEM runs until force, moment and stress residuals are below this, "
                  "then Newton takes over")
      ->capture_default_str()->check(CLI::Range(1e-300, 0.999));
  sub->add_option("--switch-tol-energy", automatic.switch_tol_energy,
                  "auto: and the kinetic energy per grain is below this, in P a^3")
      ->capture_default_str()->check(CLI::Range(1e-300, 0.999));
  sub->add_option("--auto-attempt-iterations", automatic.attempt_iterations,
                  "auto: Newton iterations (per increment) allowed to each attempt but the last (the "
                  "last has 60); an attempt that needs more hands back to DEM")
      ->capture_default_str()->check(CLI::Range(1, 1000000));
  sub->add_option("--auto-minimizer-tol", automatic.minimizer_tol,
                  "auto, mu = 0: L-BFGS (FIRE if it fails) finishes the rearrangement to this force residual "
                  "before Newton (0: straight from DEM to Newton)")
      ->capture_default_str()->check(CLI::Range(0.0, 0.999));
  sub->add_flag("!--auto-dem-first", automatic.minimizer_first,
                "auto, mu = 0: start with DEM to --switch-tol as with friction, instead of L-BFGS "
                "straight from the input state (then FIRE, then Newton)");
  sub->add_option("--max-seconds", minimize.max_seconds,
                  "lbfgs/fire: wall-time budget, s (0: none)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
}

void apply_quasistatic_args(const QuasistaticArgs& args, NewtonOptions& newton,
                            MinimizeOptions& minimize) {
  newton.linear_solver = linear_solver_from_string(args.linear_solver);
  newton.preconditioner = preconditioner_from_string(args.preconditioner);
  minimize.tol_force = newton.tol_force;
}

std::string exact_number(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::vector<std::string> quasistatic_words(const NewtonOptions& n, const AutoOptions& a,
                                           const MinimizeOptions& m, const QuasistaticArgs& args) {
  std::vector<std::string> w;
  auto option = [&w](const char* name, std::string value) {
    w.push_back(name);
    w.push_back(std::move(value));
  };
  option("--newton-tol", exact_number(n.tol_force));
  option("--linear-solver", args.linear_solver);
  option("--preconditioner", args.preconditioner);
  option("--preconditioner-refresh", std::to_string(n.refresh_krylov_iterations));
  option("--newton-divergence", exact_number(n.divergence_ratio));
  option("--newton-backbone-threshold", exact_number(n.backbone_threshold));
  option("--newton-rotation-bound", exact_number(n.rotation_step_bound));
  option("--increments-per-decade", exact_number(n.increments_per_decade));
  option("--switch-tol", exact_number(a.switch_tol_force));
  option("--switch-tol-energy", exact_number(a.switch_tol_energy));
  option("--auto-attempt-iterations", std::to_string(a.attempt_iterations));
  option("--auto-minimizer-tol", exact_number(a.minimizer_tol));
  option("--max-seconds", exact_number(m.max_seconds));
  if (n.allow_unsettled_start) w.push_back("--newton-unsettled");
  if (!n.inexact) w.push_back("--exact-linear-solves");  // sets reuse_factors = false too
  if (!n.single_precision_preconditioner) w.push_back("--double-precision-preconditioner");
  if (!a.minimizer_first) w.push_back("--auto-dem-first");
  return w;
}

void add_solver_option(CLI::App* sub, std::string& solver, const std::string& help) {
  sub->add_option("--solver", solver, help)
      ->capture_default_str()
      ->check(CLI::IsMember({"dem", "newton", "auto", "lbfgs", "fire"}));
}

void add_checkpoint_option(CLI::App* sub, DemOptions& dem) {
  sub->add_option("--checkpoint-seconds", dem.checkpoint_seconds,
                  "Wall time between checkpoints of the preparation (its state and record, "
                  "from which the same command run again resumes after a crash or a kill)")
      ->capture_default_str()->check(CLI::PositiveNumber);
}

void print_result(const StateReport& report, const DemSummary* s, bool json,
                  double wall_seconds) {
  if (json) {
    nlohmann::json j = to_json(report);
    j["steps"] = s ? s->steps : 0;
    j["wall_seconds"] = wall_seconds;
    if (s) {
      j["termination"] = to_string(s->termination);
      j["message"] = s->message;
    }
    std::cout << j.dump(2) << std::endl;
    return;
  }
  std::cout << format_report(report);
  if (s) {
    std::printf("solver: %s (%s), %ld DEM steps, %ld list rebuilds, simulated time %.4g "
                "sqrt(m/(aP))\n",
                to_string(s->termination).c_str(), s->message.c_str(), s->steps, s->rebuilds,
                s->simulated_time);
  }
  std::printf("wall time: %.3f s\n", wall_seconds);
}

}  // namespace granpack::cli
