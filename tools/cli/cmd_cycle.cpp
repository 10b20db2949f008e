// granpack cycle: the pressure cycle P0 -> Pmax -> P0 of paper section III, resumable.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "cycle_moduli.hpp"
#include "progress.hpp"
#include "protocol/cycle_run.hpp"
#include "shared_options.hpp"

namespace granpack::cli {

namespace {
struct CycleArgs {
  std::string solver = "dem";
  bool json = false, quiet = false, newton_log = false, moduli = false;
  QuasistaticArgs quasistatic;
  CycleRunOptions run;
};
}  // namespace

Command add_cycle(CLI::App& app) {
  auto args = std::make_shared<CycleArgs>();
  CycleOptions& c = args->run.cycle;
  CLI::App* sub = app.add_subcommand(
      "cycle",
      "Pressure cycle P0 -> Pmax -> P0 in steps of a factor (paper: sqrt(10)); every level an "
      "equilibrium by the paper's four criteria. Writes DIR/cycle.csv (one row per level), "
      "DIR/states/level-NNN.gps and DIR/summary.json. Run again with the same command, it "
      "resumes after the last finished level. Exits 3 if a level does not reach "
      "equilibrium, 130 if interrupted (finished levels are kept).");
  sub->add_option("input", args->run.input, "Initial state file (.gps native, .xyz extended XYZ, .data LAMMPS data, .dump LAMMPS dump; only .gps carries a contact history)")
      ->required()->check(CLI::ExistingFile);
  sub->add_option("--pmax", c.max_pressure, "Highest pressure Pmax, Pa (paper: 1e8)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--pmin", c.initial_pressure,
                  "P0, Pa: first and last level (default: the input state's pressure)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--factor", c.factor,
                  "Ratio of successive pressure levels (paper: sqrt(10) = 3.16228)")
      ->capture_default_str()->check(CLI::Range(1.000001, 1e6));
  sub->add_option("--imax-up", c.inertia_up,
                  "Bound on I = eps_dot sqrt(m/(aP)) on the way up (paper: 1e-3)")
      ->capture_default_str()->check(CLI::Range(1e-12, 1.0));
  sub->add_option("--imax-down", c.inertia_down,
                  "Bound on I on the way down (paper: 1e-4; 1e-5 for D)")
      ->capture_default_str()->check(CLI::Range(1e-12, 1.0));
  sub->add_option("--imax-down-contraction", c.inertia_down_contraction,
                  "On the way down, the bound on I while the cell contracts, if > 0 "
                  "(default: the paper's compression bound; 0: --imax-down both ways, as "
                  "before 2026-12-21, with which a directory of then resumes). Unloading "
                  "expands the cell; a network that starts to fail needs it to contract: D "
                  "at --imax-down 1e-5 both ways collapses (docs/validation.md)")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
  sub->add_option("--mu", c.friction,
                  "Friction coefficient of every level, level 0 included (paper: 0.3; 0 for "
                  "the A0 series)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  add_solver_option(sub, args->solver,
                  "Back-end of each level's relaxation: dem, newton, auto (DEM then Newton), "
                  "lbfgs or fire (mu = 0 only); see docs/solvers.md");
  sub->add_flag("!--fixed-switch-tol", c.carry_switch_tolerance,
                "auto: start every level's DEM stage at --switch-tol, "
                "instead of ten times looser than the one from which the level before on the "
                "same branch converged by Newton (docs/solvers.md; for comparison)");
  sub->add_option("--collapse-ratio", args->run.collapse_stress_ratio,
                  "A level whose mean static stress fell below this fraction of P during its "
                  "DEM relaxation collapsed (its network lost rigidity and jammed again): "
                  "said on stderr, listed in summary.json \"collapses\" (column "
                  "min_stress_ratio); reporting only")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
  sub->add_option("--out,-o", args->run.out_dir, "Output directory DIR")->required();
  sub->add_flag("--json", args->json, "Print DIR/summary.json on stdout at the end");
  sub->add_flag("--moduli", args->moduli,
                "At the end, the elastic moduli of every finished level (granpack moduli, stick "
                "contacts): K, G, K_V, G_V in DIR/moduli.csv, one row per level (joins cycle.csv "
                "on level)");
  sub->add_flag("--quiet,-q", args->quiet, "No progress lines on stderr");
  sub->add_flag("--newton-log", args->newton_log,
                "Trace every Newton iteration of every level on stderr (--solver newton or auto)");
  add_quasistatic_options(sub, c.newton, c.automatic, c.minimize, args->quasistatic);
  add_dem_options(sub, c.dem, 1e-3);
  sub->remove_option(sub->get_option("--imax"));  // --imax-up / --imax-down instead

  return [args]() {
    CycleRunOptions run = args->run;
    run.cycle.solver = solver_kind_from_string(args->solver);
    apply_quasistatic_args(args->quasistatic, run.cycle.newton, run.cycle.minimize);
    if (args->newton_log)
      run.cycle.newton.log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
    auto printer = std::make_shared<std::unique_ptr<ProgressPrinter>>();
    const bool quiet = args->quiet;
    run.on_level_start = [printer, quiet](const CycleLevel& l, int n) {
      char label[96];
      std::snprintf(label, sizeof label, "level %d/%d %s P %.4g Pa:", l.index, n - 1,
                    to_string(l.branch).c_str(), l.pressure);
      printer->reset();
      if (!quiet) std::fprintf(stderr, "cycle %s relaxing\n", label);
      *printer = std::make_unique<ProgressPrinter>(quiet, label);
    };
    const double collapse = run.collapse_stress_ratio;
    run.on_level_done = [printer, quiet, collapse](const CycleRow& r, const std::string& message, int n) {
      printer->reset();
      if (quiet) return;
      if (r.min_stress_ratio < collapse)
        std::fprintf(stderr, "cycle level %d/%d: COLLAPSE: the mean stress fell to %.2g P on the way "
                     "(the network lost rigidity and jammed again)\n", r.level.index, n - 1, r.min_stress_ratio);
      std::fprintf(stderr,
                   "cycle level %d/%d %s P %.4g Pa: phi %.6f  z* %.3f  x0 %.2f %%  |F| %.2e  "
                   "%ld steps  %.1f s\n  %s\n",
                   r.level.index, n - 1, to_string(r.level.branch).c_str(), r.level.pressure,
                   r.phi, r.z_star, 100.0 * r.x0, r.max_force_residual, r.steps, r.wall_seconds,
                   message.c_str());
    };
    attach_progress(run.cycle.dem, printer);
    const CycleRunResult r = run_cycle(run);
    printer->reset();
    if (args->moduli) write_cycle_moduli(run.out_dir, r.levels_done, {});
    if (args->json) {
      std::ifstream in(run.out_dir + "/summary.json");
      std::cout << in.rdbuf();
    } else {
      std::printf("cycle: %s (%s); %d of %d levels done (%d resumed), table %s/cycle.csv\n",
                  to_string(r.termination).c_str(), r.message.c_str(), r.levels_done,
                  r.levels_total, r.levels_resumed, run.out_dir.c_str());
      if (!r.collapses.empty()) {
        std::string list;
        for (int l : r.collapses) list += (list.empty() ? "" : ", ") + std::to_string(l);
        std::printf("cycle: %zu level(s) collapsed (mean stress below %.3g P on the way): %s\n",
                    r.collapses.size(), collapse, list.c_str());
      }
    }
    if (r.termination == Termination::Converged) return kExitOk;
    if (r.termination == Termination::Interrupted || interrupted()) return kExitInterrupted;
    return kExitNotConverged;
  };
}

}  // namespace granpack::cli
