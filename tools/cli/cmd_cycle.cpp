// granpack cycle: the pressure cycle P0 -> Pmax -> P0 of paper section III, resumable.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "io/directory_lock.hpp"
#include "field_options.hpp"
#include "progress.hpp"
#include "protocol/cycle_moduli.hpp"
#include "protocol/cycle_run.hpp"
#include "shared_options.hpp"

namespace granpack::cli {

namespace {

struct CycleArgs {
  bool json = false, quiet = false, newton_log = false, moduli = false;
  ModuliOptions moduli_options;  // cycle --moduli: --contacts (stick by default)
  CycleRunOptions run;
};

constexpr const char* kCycleHelp =
    "Pressure cycle P0 -> Pmax -> P0 in steps of a factor (paper: sqrt(10)); every level an "
    "equilibrium by the paper's four criteria. Writes DIR/cycle.csv (one row per level), "
    "DIR/states/level-NNN.gps and DIR/summary.json. Run again with the same command, it "
    "resumes after the last finished level. Exits 3 if a level does not reach "
    "equilibrium, 130 if interrupted (finished levels are kept).";

// The command's options: input, DIR, the cycle's fields, output switches, then the
// back-ends' groups. The DEM inertia bounds are the cycle's (--imax-up, --imax-down).
void add_cycle_options(CLI::App* sub, CycleArgs& a) {
  sub->add_option("input", a.run.input, "Initial state file (.gps native, .xyz extended XYZ, "
                  ".data LAMMPS data, .dump LAMMPS dump; only .gps carries a contact history)")
      ->required()->check(CLI::ExistingFile);
  sub->add_option("--out,-o", a.run.out_dir, "Output directory DIR")->required();
  add_fields(sub, a.run.cycle);
  sub->add_flag("--json", a.json, "Print DIR/summary.json on stdout at the end");
  sub->add_flag("--moduli", a.moduli,
                "At the end, the elastic moduli of every finished level (granpack moduli): "
                "K, G, K_V, G_V in DIR/moduli.csv, one row per level (joins cycle.csv on level)");
  add_fields(sub, a.moduli_options, {"eigenvalues", "eigen_tolerance", "rattler_threshold"});
  sub->add_flag("--quiet,-q", a.quiet, "No progress lines on stderr");
  add_quasistatic_options(sub, a.run.cycle.newton, a.run.cycle.automatic, a.run.cycle.minimize);
  add_dem_options(sub, a.run.cycle.dem, 1e-3, {"imax", "imax_contraction"});
  add_fields(sub, a.run);
  sub->add_flag("--newton-log", a.newton_log,
                "Trace every Newton iteration of every level on stderr (--solver newton or auto)")
      ->group(kDiagnostics);
}

// Progress on stderr: a line when a level starts, the DEM progress while it relaxes, its
// row when it is done (and a collapse said loudly). Returns the printer slot (reset it to
// end a live line).
std::shared_ptr<std::unique_ptr<ProgressPrinter>> attach_level_printers(CycleRunOptions& run,
                                                                         bool quiet) {
  auto printer = std::make_shared<std::unique_ptr<ProgressPrinter>>();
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
  return printer;
}

// The result on stdout (DIR/summary.json with --json) and the exit status.
int report_cycle(const CycleRunResult& r, const CycleRunOptions& run, bool json) {
  if (json) {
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
                  r.collapses.size(), run.collapse_stress_ratio, list.c_str());
    }
  }
  if (r.termination == Termination::Converged) return kExitOk;
  if (r.termination == Termination::Interrupted || interrupted()) return kExitInterrupted;
  return kExitNotConverged;
}

}  // namespace

Command add_cycle(CLI::App& app) {
  auto args = std::make_shared<CycleArgs>();
  add_cycle_options(app.add_subcommand("cycle", kCycleHelp), *args);
  return [args]() {
    CycleRunOptions run = args->run;
    share_newton_target(run.cycle.newton, run.cycle.minimize);
    if (args->newton_log) run.cycle.on_iteration = trace_newton;
    const auto printer = attach_level_printers(run, args->quiet);
    run.on_warning = [](const std::string& w) { std::fprintf(stderr, "granpack: warning: %s\n", w.c_str()); };
    std::filesystem::create_directories(run.out_dir);
    const DirectoryLock lock(DirectoryLock::file_in(run.out_dir), "cycle");  // held to the end
    const CycleRunResult r = run_cycle(run);
    printer->reset();
    if (args->moduli) write_cycle_moduli(run.out_dir, r.levels_done, args->moduli_options);
    if (r.termination == Termination::NumericalFailure)  // summary.json records it too
      throw RunFailure(to_string(r.termination), "cycle: " + r.message);
    return report_cycle(r, run, args->json);
  };
}

}  // namespace granpack::cli
