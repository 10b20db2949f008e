#include "shared_options.hpp"

#include <cstdio>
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
