// --solver auto (relaxer.hpp, AutoOptions): DEM until the network is settled, then Newton,
// back to DEM with tighter switch tolerances when Newton fails; for mu = 0 the enthalpy
// minimisers first, and between DEM and Newton.
#include <algorithm>

#include "dem/dem_solver.hpp"
#include "minimize/minimizer.hpp"
#include "relax/relax_stages.hpp"

namespace granpack {

namespace {

// auto, mu = 0: an L-BFGS stage ending with max(force residual, stress error) above this
// hands over to FIRE (below it, Newton's basin has been reached in every case measured).
constexpr double kLbfgsEnough = 1e-4;
// Evaluations per grain allowed to each minimiser of auto's minimisers-first stage (mu = 0).
constexpr long kFirstStageBudget = 4;

// When FIRE follows L-BFGS in a minimiser stage.
//   FinishStall (from the input state): L-BFGS stopped short of its tolerance but below
//     kLbfgsEnough; FIRE takes it past its stall. Above kLbfgsEnough the stage has failed.
//   Rescue (after DEM): L-BFGS ended above kLbfgsEnough, or NLopt is not built in; FIRE
//     starts from L-BFGS's state if it beat the state before, else from that state.
enum class FireRule { FinishStall, Rescue };

class AutoStrategy {
 public:
  AutoStrategy(Packing& packing, const RelaxOptions& o, RelaxSummary& r)
      : packing_(packing), o_(o), a_(o.automatic), r_(r),
        tol_force_(a_.switch_tol_force), tol_energy_(a_.switch_tol_energy) {}

  // The strategy: minimisers first (mu = 0), then DEM and Newton attempts, then DEM alone.
  void run() {
    bool done = minimizers_first_apply() && minimizers_first();
    for (int attempt = 1; attempt <= a_.max_attempts && !done; ++attempt) {
      const Attempt outcome = dem_then_newton(attempt);
      if (outcome == Attempt::Ended) done = true;
      if (outcome != Attempt::Retry) break;
      tol_force_ /= a_.retry_factor;
      tol_energy_ /= a_.retry_factor;
    }
    if (!done) {
      dem_to_user_criteria();
    } else if (r_.termination == Termination::Converged) {
      judge(r_, o_.target.criteria);
    }
  }

 private:
  enum class Attempt { Ended, Retry, GiveUp };

  bool frictionless_stage() const {
    return packing_.material.friction == 0.0 && a_.minimizer_tol > 0.0;
  }
  bool minimizers_first_apply() const {
    return frictionless_stage() && a_.minimizer_first && have_nlopt();
  }

  MinimizeSummary minimizer_stage(const MinimizeOptions& m, FireRule rule, double before);
  bool minimizers_first();
  Attempt dem_then_newton(int attempt);
  bool newton_attempt(bool last);
  bool interrupted_in(const MinimizeSummary& s);
  void dem_to_user_criteria();

  Packing& packing_;
  const RelaxOptions& o_;
  const AutoOptions& a_;
  RelaxSummary& r_;
  double tol_force_, tol_energy_;  // the current switch tolerances
  std::string log_;                // the account of the stages, for the message
  // A capped Newton attempt failed from the present state (put back) and nothing has moved
  // it since: the next capped attempt from it would repeat the same iterations.
  bool failed_from_here_ = false;
};

// L-BFGS, then FIRE by `rule`; `before`: max(force residual, stress error) of the state the
// stage starts from (FireRule::Rescue).
MinimizeSummary AutoStrategy::minimizer_stage(const MinimizeOptions& m, FireRule rule,
                                              double before) {
  MinimizeSummary fs;
  bool need_fire = rule == FireRule::Rescue;
  if (have_nlopt()) {
    const Packing start = packing_;
    fs = minimize_enthalpy(packing_, m, MinimizerKind::Lbfgs, o_.target);
    r_.minimizer_steps += fs.iterations;
    log_ += "L-BFGS " + std::to_string(fs.iterations) + " evaluations to " +
            sci(fs.residual.max_force_residual) + " (" + to_string(fs.termination) + "); ";
    const double worst = worst_residual(fs.residual);
    if (rule == FireRule::FinishStall) {
      need_fire = fs.termination != Termination::Converged &&
                  fs.termination != Termination::Interrupted && worst < kLbfgsEnough;
    } else {
      need_fire = fs.termination != Termination::Interrupted && !(worst < kLbfgsEnough);
      if (need_fire && !(worst < before)) packing_ = start;  // worse: FIRE from before
    }
  }
  if (need_fire) {
    fs = minimize_enthalpy(packing_, m, MinimizerKind::Fire, o_.target);
    r_.minimizer_steps += fs.iterations;
    log_ += "FIRE " + std::to_string(fs.iterations) + " steps to " +
            sci(fs.residual.max_force_residual) + " (" + to_string(fs.termination) + "); ";
  }
  return fs;
}

// An interrupted minimiser ends the run with its state.
bool AutoStrategy::interrupted_in(const MinimizeSummary& s) {
  if (s.termination != Termination::Interrupted) return false;
  r_.termination = s.termination;
  r_.residual = s.residual;
  r_.message = log_ + s.message;
  return true;
}

// mu = 0: L-BFGS from the input state, FIRE past its stall, Newton (AutoOptions). True
// when that ended the run; otherwise the DEM path follows, from the minimisers' state
// unless they made it worse than the switch tolerance.
bool AutoStrategy::minimizers_first() {
  const Packing start = packing_;
  MinimizeOptions m = o_.minimize;
  m.tol_force = std::max(a_.minimizer_tol, o_.newton.tol_force);
  m.max_seconds = a_.minimizer_seconds;
  // A budget, so that a step that sets off a long rearrangement (A0, n = 4000,
  // 31.6 -> 100 kPa: L-BFGS converges only after 46 819 evaluations, 12 n, no cheaper than
  // DEM there; docs/solvers.md) goes to the DEM path soon: a step without one needs
  // ~1.5 n (5 700 evaluations at n = 4000, 8 500 to its stall; FIRE after it 1 300 steps).
  m.max_iterations =
      std::min<long>(m.max_iterations, std::max<long>(2000, kFirstStageBudget * packing_.size()));
  const MinimizeSummary fs = minimizer_stage(m, FireRule::FinishStall, 0.0);
  if (interrupted_in(fs)) return true;
  if (fs.termination == Termination::Converged) {
    if (newton_attempt(false)) {
      // The next level of a cycle starts its DEM path (if needed) at the default.
      r_.newton_switch_tol = a_.switch_tol_force;
      return true;
    }
    log_ += "; ";
  }
  if (!(worst_residual(fs.residual) < a_.switch_tol_force)) packing_ = start;
  log_ += "DEM path: ";
  return false;
}

// DEM to the current switch tolerances, the minimisers (mu = 0), then Newton.
AutoStrategy::Attempt AutoStrategy::dem_then_newton(int attempt) {
  DemOptions d = dem_options(o_);
  const EquilibriumCriteria& user = o_.target.criteria;
  d.criteria.tol_force = std::max(tol_force_, user.tol_force);
  d.criteria.tol_energy = std::max(tol_energy_, user.tol_energy);
  const DemSummary ds = DemSolver(d).run(packing_);
  add(r_, ds);
  log_ += "DEM " + std::to_string(ds.steps) + " steps to eps_F = " + sci(d.criteria.tol_force) +
          " (" + to_string(ds.termination) + "); ";
  if (ds.termination == Termination::Interrupted ||
      ds.termination == Termination::NumericalFailure) {
    r_.message = log_ + ds.message;
    return Attempt::Ended;
  }
  if (frictionless_stage()) {
    MinimizeOptions m = o_.minimize;
    // To minimizer_tol, or only to the user's target when that is looser (a 1e-4 target
    // need not pay L-BFGS's way to 1e-6: A0, n = 4000, 92 000 evaluations).
    m.tol_force = std::min(std::max(a_.minimizer_tol, o_.newton.tol_force), d.criteria.tol_force);
    m.max_seconds = a_.minimizer_seconds;
    if (interrupted_in(minimizer_stage(m, FireRule::Rescue, worst_residual(ds.residual))))
      return Attempt::Ended;
  }
  // The last attempt: the last allowed, or DEM could not go further before the next
  // (neither tolerance would tighten; a relative margin, since the tolerances are
  // products of powers of retry_factor that round a few ulp off the user's).
  auto tightens = [](double next, double floor, double now) {
    return std::max(next, floor) < now * (1.0 - 1e-9);
  };
  const bool last =
      attempt == a_.max_attempts ||
      (!tightens(tol_force_ / a_.retry_factor, user.tol_force, d.criteria.tol_force) &&
       !tightens(tol_energy_ / a_.retry_factor, user.tol_energy, d.criteria.tol_energy));
  if (ds.steps > 0 || frictionless_stage()) failed_from_here_ = false;
  // A state that already met these tolerances (DEM 0 steps) and that a capped attempt
  // failed from goes straight to the tighter DEM stage: the same attempt again would end
  // the same way (D, n = 4000, 100 kPa from 1e-3: two 20-iteration attempts to 1.9e-6).
  if (failed_from_here_ && !last) {
    log_ += "Newton skipped (it failed from this state), back to DEM; ";
    return Attempt::Retry;
  }
  if (newton_attempt(last)) {
    r_.newton_switch_tol = d.criteria.tol_force;
    return Attempt::Ended;
  }
  failed_from_here_ = true;
  log_ += ", back to DEM; ";
  return last ? Attempt::GiveUp : Attempt::Retry;
}

// One Newton attempt from the current state: true when it ends the run (converged, at the
// round-off floor, or interrupted); otherwise the state is put back. `last`: no DEM retry
// follows, so the attempt keeps NewtonOptions::max_iterations.
bool AutoStrategy::newton_attempt(bool last) {
  const Packing before = packing_;
  NewtonOptions no = o_.newton;
  if (!last) no.max_iterations = std::min(no.max_iterations, a_.attempt_iterations);
  const NewtonSummary ns = NewtonSolver(no).run(packing_, o_.target);
  add(r_, ns);
  ++r_.newton_attempts;
  if (ns.termination == Termination::Converged || ns.round_off_limited ||
      ns.termination == Termination::Interrupted) {
    log_ += "Newton: " + ns.message;
    r_.message = log_;
    return true;
  }
  packing_ = before;
  log_ += "Newton failed (" + ns.message + ")";
  return false;
}

void AutoStrategy::dem_to_user_criteria() {
  const DemSummary ds = DemSolver(dem_options(o_)).run(packing_);
  add(r_, ds);
  log_ += "DEM " + std::to_string(ds.steps) + " steps to the final criteria: " + ds.message;
  r_.message = log_;
}

}  // namespace

void run_auto_strategy(Packing& packing, const RelaxOptions& o, RelaxSummary& r) {
  AutoStrategy(packing, o, r).run();
}

}  // namespace granpack
