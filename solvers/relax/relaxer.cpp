#include "relax/relaxer.hpp"

#include <chrono>
#include <cmath>

#include "dem/dem_solver.hpp"
#include "minimize/minimizer.hpp"
#include "model/errors.hpp"
#include "relax/relax_stages.hpp"

namespace granpack {

SolverKind solver_kind_from_string(const std::string& s) {
  if (s == "dem") return SolverKind::Dem;
  if (s == "newton") return SolverKind::Newton;
  if (s == "auto") return SolverKind::Auto;
  if (s == "lbfgs") return SolverKind::Lbfgs;
  if (s == "fire") return SolverKind::Fire;
  throw InputError("solver = '" + s + "': must be one of dem, newton, auto, lbfgs, fire");
}

std::string to_string(SolverKind k) {
  switch (k) {
    case SolverKind::Dem: return "dem";
    case SolverKind::Newton: return "newton";
    case SolverKind::Auto: return "auto";
    case SolverKind::Lbfgs: return "lbfgs";
    case SolverKind::Fire: return "fire";
  }
  return "?";
}

void AutoOptions::validate() const { check_fields(*this, "AutoOptions"); }

DemOptions dem_options(const RelaxOptions& o) { return towards(o.dem, o.target); }

void judge(RelaxSummary& r, const EquilibriumCriteria& c) {
  const EquilibriumReport& e = r.residual;
  r.residual.equilibrium = e.max_force_residual < c.tol_force &&
                           e.max_moment_residual < c.tol_force && e.stress_error < c.tol_force &&
                           e.kinetic_energy < c.tol_energy;
  if (r.termination == Termination::Converged && !r.residual.equilibrium)
    r.termination = Termination::NoConvergence;
}

void add(RelaxSummary& r, const DemSummary& s) {
  r.dem_steps += s.steps;
  r.dem_rebuilds += s.rebuilds;
  r.dem_simulated_time += s.simulated_time;
  r.dem_seconds += s.wall_seconds;
  if (!std::isnan(s.min_stress_ratio) && !(r.min_stress_ratio <= s.min_stress_ratio))
    r.min_stress_ratio = s.min_stress_ratio;  // the first DEM stage, or a lower one
  r.residual = s.residual;
  r.termination = s.termination;
}

void add(RelaxSummary& r, const NewtonSummary& s) {
  r.iterations += s.iterations;
  r.factorizations += s.factorizations;
  r.krylov_iterations += s.krylov_iterations;
  r.stagnated_solves += s.stagnated_solves;
  r.newton_seconds += s.wall_seconds;
  r.assembly_seconds += s.assembly_seconds;
  r.linear_seconds += s.linear_seconds;
  r.factorization_seconds += s.factorization_seconds;
  r.residual = s.residual;
  // Stalled at round-off: as good as this state can be represented; judge() decides.
  r.termination = s.round_off_limited ? Termination::Converged : s.termination;
}

void RelaxOptions::validate() const {
  target.validate();
  dem_options(*this).validate();
  newton.validate();
  automatic.validate();
  if (solver == SolverKind::Lbfgs || solver == SolverKind::Fire) minimize.validate();
}

namespace {

void relax_dem(Packing& packing, const RelaxOptions& o, RelaxSummary& r) {
  const DemSummary s = run_dem(packing, o.dem, o.target);
  add(r, s);
  r.message = s.message;
}

void relax_newton(Packing& packing, const RelaxOptions& o, RelaxSummary& r) {
  const NewtonSummary s = NewtonSolver(o.newton).run(packing, o.target);
  add(r, s);
  r.newton_attempts = 1;
  r.message = "newton: " + s.message;
  judge(r, o.target.criteria);
}

void relax_minimizer(Packing& packing, const RelaxOptions& o, RelaxSummary& r) {
  const MinimizeSummary s = minimize_enthalpy(
      packing, o.minimize,
      o.solver == SolverKind::Lbfgs ? MinimizerKind::Lbfgs : MinimizerKind::Fire, o.target);
  r.iterations = s.iterations;
  r.residual = s.residual;
  r.termination = s.termination;
  r.message = to_string(o.solver) + ": " + s.message;
  judge(r, o.target.criteria);
}

}  // namespace

RelaxSummary relax(Packing& packing, const RelaxOptions& o) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  o.validate();
  RelaxSummary r;
  r.solver = o.solver;
  switch (o.solver) {
    case SolverKind::Dem: relax_dem(packing, o, r); break;
    case SolverKind::Newton: relax_newton(packing, o, r); break;
    case SolverKind::Lbfgs:
    case SolverKind::Fire: relax_minimizer(packing, o, r); break;
    case SolverKind::Auto:
      run_auto_strategy(packing, o, r);
      r.message = "auto: " + r.message;
      break;
  }
  r.wall_seconds = std::chrono::duration<double>(clock::now() - t0).count();
  return r;
}

}  // namespace granpack
