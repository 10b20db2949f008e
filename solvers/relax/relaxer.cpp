#include "relax/relaxer.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "dem/dem_solver.hpp"
#include "minimize/minimizer.hpp"
#include "model/errors.hpp"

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

namespace {

NewtonOptions newton_options(const RelaxOptions& o) {
  NewtonOptions n = o.newton;
  n.pressure = o.dem.pressure;
  if (!n.interrupted) n.interrupted = o.dem.interrupted;
  return n;
}

MinimizeOptions minimize_options(const RelaxOptions& o) {
  MinimizeOptions m = o.minimize;
  m.pressure = o.dem.pressure;
  if (!m.interrupted) m.interrupted = o.dem.interrupted;
  return m;
}

// The user's criteria on a quasistatic result (no velocities: kinetic energy 0).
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

// auto, mu = 0: an L-BFGS stage ending with max(force residual, stress error) above this
// hands over to FIRE (below it, Newton's basin has been reached in every case measured).
constexpr double kLbfgsEnough = 1e-4;
// Evaluations per grain allowed to each minimiser of auto's minimisers-first stage (mu = 0).
constexpr long kFirstStageBudget = 4;

std::string sci(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2g", v);
  return b;
}

}  // namespace

void RelaxOptions::validate() const {
  dem.validate();
  newton_options(*this).validate();
  automatic.validate();
  if (solver == SolverKind::Lbfgs || solver == SolverKind::Fire) minimize_options(*this).validate();
}

RelaxSummary relax(Packing& packing, const RelaxOptions& o) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  o.validate();
  RelaxSummary r;
  r.solver = o.solver;
  auto seconds = [&] { return std::chrono::duration<double>(clock::now() - t0).count(); };
  switch (o.solver) {
    case SolverKind::Dem: {
      DemSolver dem(o.dem);
      const DemSummary s = dem.run(packing);
      add(r, s);
      r.message = s.message;
      break;
    }
    case SolverKind::Newton: {
      NewtonSolver newton(newton_options(o));
      const NewtonSummary s = newton.run(packing);
      add(r, s);
      r.newton_attempts = 1;
      r.message = "newton: " + s.message;
      judge(r, o.dem.criteria);
      break;
    }
    case SolverKind::Lbfgs:
    case SolverKind::Fire: {
      const MinimizeSummary s = minimize_enthalpy(
          packing, minimize_options(o),
          o.solver == SolverKind::Lbfgs ? MinimizerKind::Lbfgs : MinimizerKind::Fire);
      r.iterations = s.iterations;
      r.residual = s.residual;
      r.termination = s.termination;
      r.message = to_string(o.solver) + ": " + s.message;
      judge(r, o.dem.criteria);
      break;
    }
    case SolverKind::Auto: {
      const AutoOptions& a = o.automatic;
      double tol_f = a.switch_tol_force, tol_e = a.switch_tol_energy;
      std::string log;
      bool done = false;
      // One Newton attempt from the current state: true when it ends the run (converged,
      // at the round-off floor, or interrupted); otherwise the state is put back. `last`:
      // no DEM retry follows, so the attempt keeps NewtonOptions::max_iterations.
      auto newton_attempt = [&](std::string& text, bool last) {
        const Packing before = packing;
        NewtonOptions no = newton_options(o);
        if (!last) no.max_iterations = std::min(no.max_iterations, a.attempt_iterations);
        NewtonSolver newton(no);
        const NewtonSummary ns = newton.run(packing);
        add(r, ns);
        ++r.newton_attempts;
        if (ns.termination == Termination::Converged || ns.round_off_limited ||
            ns.termination == Termination::Interrupted) {
          text += "Newton: " + ns.message;
          r.message = text;
          return true;
        }
        packing = before;
        text += "Newton failed (" + ns.message + ")";
        return false;
      };
      if (packing.material.friction == 0.0 && a.minimizer_tol > 0.0 && a.minimizer_first &&
          have_nlopt()) {
        // L-BFGS from the input state, FIRE past its stall, Newton (see AutoOptions).
        const Packing start = packing;
        MinimizeOptions m = minimize_options(o);
        m.tol_force = std::max(a.minimizer_tol, o.newton.tol_force);
        m.max_seconds = a.minimizer_seconds;
        // A budget, so that a step that sets off a long rearrangement (A0, n = 4000,
        // 31.6 -> 100 kPa: L-BFGS converges only after 46 819 evaluations, 12 n, no cheaper
        // than DEM there; docs/solvers.md) goes to the DEM path soon: a step without one
        // needs ~1.5 n (5 700 evaluations at n = 4000, 8 500 to its stall; FIRE after it
        // 1 300 steps).
        m.max_iterations = std::min<long>(m.max_iterations,
                                          std::max<long>(2000, kFirstStageBudget * packing.size()));
        MinimizeSummary fs = minimize_enthalpy(packing, m, MinimizerKind::Lbfgs);
        r.minimizer_steps += fs.iterations;
        log += "L-BFGS " + std::to_string(fs.iterations) + " evaluations to " +
               sci(fs.residual.max_force_residual) + " (" + to_string(fs.termination) + "); ";
        auto worst = [](const MinimizeSummary& x) {
          return std::max(x.residual.max_force_residual, x.residual.stress_error);
        };
        if (fs.termination != Termination::Converged && fs.termination != Termination::Interrupted &&
            worst(fs) < kLbfgsEnough) {
          fs = minimize_enthalpy(packing, m, MinimizerKind::Fire);
          r.minimizer_steps += fs.iterations;
          log += "FIRE " + std::to_string(fs.iterations) + " steps to " +
                 sci(fs.residual.max_force_residual) + " (" + to_string(fs.termination) + "); ";
        }
        if (fs.termination == Termination::Interrupted) {
          r.termination = fs.termination;
          r.residual = fs.residual;
          r.message = "auto: " + log + fs.message;
          r.wall_seconds = seconds();
          return r;
        }
        if (fs.termination == Termination::Converged) {
          done = newton_attempt(log, false);
          // The next level of a cycle starts its DEM path (if needed) at the default.
          if (done) r.newton_switch_tol = a.switch_tol_force;
          if (!done) log += "; ";
        }
        if (!done) {
          // Short of minimizer_tol: the DEM path, from the minimisers' state unless they
          // made it worse than the switch tolerance.
          if (!(worst(fs) < a.switch_tol_force)) packing = start;
          log += "DEM path: ";
        }
      }
      for (int attempt = 1; attempt <= a.max_attempts && !done; ++attempt) {
        DemOptions d = o.dem;
        d.criteria.tol_force = std::max(tol_f, o.dem.criteria.tol_force);
        d.criteria.tol_energy = std::max(tol_e, o.dem.criteria.tol_energy);
        DemSolver dem(d);
        const DemSummary ds = dem.run(packing);
        add(r, ds);
        log += "DEM " + std::to_string(ds.steps) + " steps to eps_F = " + sci(d.criteria.tol_force) +
               " (" + to_string(ds.termination) + "); ";
        if (ds.termination == Termination::Interrupted ||
            ds.termination == Termination::NumericalFailure) {
          r.message = log + ds.message;
          done = true;
          break;
        }
        if (packing.material.friction == 0.0 && a.minimizer_tol > 0.0) {
          MinimizeOptions m = minimize_options(o);
          // To minimizer_tol, or only to the user's target when that is looser (a 1e-4
          // target need not pay L-BFGS's way to 1e-6: A0, n = 4000, 92 000 evaluations).
          m.tol_force = std::min(std::max(a.minimizer_tol, o.newton.tol_force), d.criteria.tol_force);
          m.max_seconds = a.minimizer_seconds;
          MinimizeSummary fs;
          bool need_fire = true;
          if (have_nlopt()) {
            const Packing start = packing;
            fs = minimize_enthalpy(packing, m, MinimizerKind::Lbfgs);
            r.minimizer_steps += fs.iterations;
            log += "L-BFGS " + std::to_string(fs.iterations) + " evaluations to " +
                   sci(fs.residual.max_force_residual) + " (" + to_string(fs.termination) + "); ";
            const double worst = std::max(fs.residual.max_force_residual, fs.residual.stress_error);
            need_fire = fs.termination != Termination::Interrupted && !(worst < kLbfgsEnough);
            if (need_fire && !(worst < std::max(ds.residual.max_force_residual, ds.residual.stress_error)))
              packing = start;  // worse than DEM left it: FIRE from DEM's state
          }
          if (need_fire) {
            fs = minimize_enthalpy(packing, m, MinimizerKind::Fire);
            r.minimizer_steps += fs.iterations;
            log += "FIRE " + std::to_string(fs.iterations) + " steps to " + sci(m.tol_force) + " (" +
                   to_string(fs.termination) + "); ";
          }
          if (fs.termination == Termination::Interrupted) {
            r.termination = fs.termination;
            r.residual = fs.residual;
            r.message = log + fs.message;
            done = true;
            break;
          }
        }
        // The last attempt: the last allowed, or DEM could not go further before the next
        // (neither tolerance would tighten; a relative margin, since the tolerances are
        // products of powers of retry_factor that round a few ulp off the user's).
        auto tightens = [&](double next, double user, double now) {
          return std::max(next, user) < now * (1.0 - 1e-9);
        };
        const bool last =
            attempt == a.max_attempts ||
            (!tightens(tol_f / a.retry_factor, o.dem.criteria.tol_force, d.criteria.tol_force) &&
             !tightens(tol_e / a.retry_factor, o.dem.criteria.tol_energy, d.criteria.tol_energy));
        if (newton_attempt(log, last)) {
          r.newton_switch_tol = d.criteria.tol_force;
          done = true;
          break;
        }
        log += ", back to DEM; ";
        if (last) break;
        tol_f /= a.retry_factor;
        tol_e /= a.retry_factor;
      }
      if (!done) {
        DemSolver dem(o.dem);
        const DemSummary ds = dem.run(packing);
        add(r, ds);
        log += "DEM " + std::to_string(ds.steps) + " steps to the final criteria: " + ds.message;
        r.message = log;
      } else if (r.termination == Termination::Converged) {
        judge(r, o.dem.criteria);
      }
      r.message = "auto: " + r.message;
      break;
    }
  }
  r.wall_seconds = seconds();
  return r;
}

}  // namespace granpack
