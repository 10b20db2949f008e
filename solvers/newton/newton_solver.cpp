// NewtonSolver::run: the main loop and its stop rules (newton_run.hpp); the step of each
// iteration is in newton_step.cpp.
#include "newton/newton_solver.hpp"

#include "common/runaway_guard.hpp"

#include <algorithm>
#include <cmath>

#include "model/errors.hpp"
#include "newton/newton_run.hpp"

namespace granpack {

void NewtonOptions::validate() const {
  check_fields(*this, "NewtonOptions");
}

NewtonSolver::NewtonSolver(NewtonOptions options) : opt_(std::move(options)) {
  opt_.validate();
}

NewtonSummary NewtonSolver::run(Packing& packing, const SolveTarget& target) {
  target.validate();
  return NewtonRun(opt_, target, packing).run();
}

namespace {

bool converged(const EquilibriumReport& r, double tol, bool frictional) {
  return r.max_force_residual < tol && r.stress_error < tol &&
         (!frictional || r.max_moment_residual < tol);
}

std::string fmt(double v) { return format_number(v, 3); }

// Validates the packing and zeroes its velocities (a quasistatic state has none).
Packing& at_rest(Packing& p) {
  p.validate();
  for (int k = 0; k < p.size(); ++k) {
    p.velocity[k].setZero();
    p.angular_velocity[k].setZero();
  }
  p.cell.strain_rate.setZero();
  return p;
}

}  // namespace

NewtonRun::NewtonRun(const NewtonOptions& options, const SolveTarget& target, Packing& packing)
    : opt_(options),
      target_(target),
      t0_(Clock::now()),
      p_(at_rest(packing)),
      model_(p_, target.pressure, options.skin),
      solver_(options.linear_solver) {
  solver_.set_reuse_preconditioner(opt_.reuse_factors);
  solver_.set_refresh_iterations(opt_.refresh_krylov_iterations);
  solver_.set_single_precision_preconditioner(opt_.single_precision_preconditioner);
  // Inexact Newton accepts a stagnated GMRES solve that meets its loosest forcing term;
  // exact solves (NewtonOptions::inexact false) keep the strict bound.
  solver_.set_stagnation_tolerance(opt_.inexact ? kMaxForcing : 1e-6);
  model_.set_preconditioner_matrix(opt_.preconditioner);
  frictional_ = model_.frictional();
  symmetric_ = !frictional_;
  diameter_ = p_.mean_diameter();
  model_.set_return_mapping(frictional_ && !opt_.fixed_statuses);
  // Increments geometric in P from the current mean stress P0 (one when P0 ~ P).
  model_.begin_increment(p_);
  model_.evaluate(p_, false);
  ++sum_.residual_evaluations;
  const double P = target_.pressure;
  start_pressure_ = model_.mean_stress();
  if (!(start_pressure_ > 0.0)) start_pressure_ = P;
  const double decades = std::abs(std::log10(P / start_pressure_));
  increments_ = decades < 1e-6 ? 1
                               : std::max(1, static_cast<int>(std::ceil(
                                                 decades * opt_.increments_per_decade - 1e-9)));
}

// The algorithm: per pressure increment, iterate while no stop rule holds and a step is
// taken; then write the history.
NewtonSummary NewtonRun::run() {
  for (int k = 1; k <= increments_ && !failed_; ++k) {
    begin_increment(k);
    while (iterate_and_check_can_continue() && take_step()) {
    }
    end_increment();
  }
  finish();
  return sum_;
}

void NewtonRun::begin_increment(int index) {
  const double P = target_.pressure, P0 = start_pressure_;
  const double Pk =
      index == increments_ ? P : P0 * std::pow(P / P0, static_cast<double>(index) / increments_);
  ++sum_.increments;
  if (index > 1) model_.begin_increment(p_);
  model_.set_pressure(Pk);
  // Affine predictor: the mean overlap scales as P^(2/3) (Hertz).
  model_.predict_pressure(p_, Pk);
  ++sum_.residual_evaluations;
  inc_ = IncrementState{};
  inc_.index = index;
  inc_.pressure = Pk;
  last_step_ = StepOutcome{};
  model_.set_return_mapping(frictional_ && !opt_.fixed_statuses);
}

void NewtonRun::end_increment() {
  model_.evaluate(p_, false);
  ++sum_.residual_evaluations;
  model_.commit(p_);
}

// Evaluates the iterate, updates unknowns and statuses, reports it, and applies the stop
// rules. False when the increment ends: converged, or the run stops.
bool NewtonRun::iterate_and_check_can_continue() {
  for (;;) {
    if (interrupted()) return false;
    evaluate_iterate();
    if (non_finite()) return false;
    const bool done = converged(rep_, opt_.tol_force, frictional_);
    // Semi-smooth stall: contacts that slid to equilibrium sit exactly on the Coulomb
    // cone, where the return-mapped residual has a kink and Newton's steps shrink
    // (line search < 1e-2) short of the tolerance. The statuses the return mapping
    // found here are then frozen for the rest of the increment: a smooth residual,
    // quadratic convergence, and the consistency check flips any contact that ends
    // beyond its status's dead band.
    if (frictional_ && !opt_.fixed_statuses && !inc_.frozen && inc_.last_step < 1e-2 &&
        rep_.max_force_residual < 1e-6) {
      model_.set_return_mapping(false);
      inc_.frozen = true;
    }
    if (update_statuses_if_due(done)) {
      if (statuses_unsettled()) return false;
      continue;  // a new residual function: evaluate again
    }
    report_iteration();
    if (done) return false;
    record_progress();
    return !(at_round_off_floor() || stalled() || not_settled() || diverging() ||
             out_of_iterations());
  }
}

void NewtonRun::evaluate_iterate() {
  model_.evaluate(p_, false);
  ++sum_.residual_evaluations;
  if (update_unknowns()) {
    model_.evaluate(p_, false);
    ++sum_.residual_evaluations;
  }
  rep_ = model_.report();
}

// Backbone of the current contacts (unknowns.hpp); rattlers are moved out of contact.
// True when grains moved or the unknowns changed.
bool NewtonRun::update_unknowns() {
  Unknowns u = select_unknowns(model_.contact_forces(), p_.size(), p_.material.friction,
                               opt_.backbone_threshold, opt_.rattler_load);
  const double margin = opt_.rattler_margin * std::max(model_.mean_overlap(), 1e-12 * diameter_);
  const bool moved = free_rattlers(model_, p_, u, margin);
  sum_.rattlers = u.rattlers;
  if (u.active == model_.active()) return moved;
  model_.set_active(u.active, u.pinned);
  return true;
}

// Return mapping once the iterate is close (fewer passes than waiting for full
// convergence), when the line search makes poor progress (a slip contact whose trial
// force passes through zero makes the fixed-status residual discontinuous), and always
// once more at convergence. True when some status changed.
bool NewtonRun::update_statuses_if_due(bool converged_here) {
  if (!frictional_ ||
      !(converged_here || rep_.max_force_residual < 1e-6 || inc_.last_step < 0.1))
    return false;
  const int changed = model_.update_statuses();
  inc_.last_step = 1.0;
  if (changed == 0) return false;
  inc_.fnorm_prev = -1.0;  // a new residual function: restart the forcing terms
  ++inc_.passes;
  ++sum_.status_passes;
  last_step_ = StepOutcome{};
  return true;
}

void NewtonRun::report_iteration() const {
  if (!target_.on_iteration) return;
  IterationSummary s;
  s.source = IterationSource::Newton;
  s.iteration = inc_.iterations;
  s.residual = rep_;
  s.increment = inc_.index;
  s.increments = increments_;
  s.contacts = model_.touching();
  s.sliding = model_.sliding();
  s.rattlers = sum_.rattlers;
  s.dofs = model_.dofs();
  if (frictional_) model_.status_margins(s.slip_margin_min, s.stick_margin_max);
  s.worst_force = model_.worst_grain(false);
  if (frictional_) s.worst_moment = model_.worst_grain(true);
  s.step_taken = last_step_.accepted;
  s.step_length = last_step_.length;
  s.step_cap = last_step_.cap;
  s.rotation_bounded = last_step_.rotation_bounded;
  s.shift = last_step_.shift;
  s.linear_residual = last_step_.linear_residual;
  s.forcing_term = last_step_.forcing_term;
  s.step_krylov_iterations = last_step_.krylov_iterations;
  s.step_factorizations = last_step_.factorizations;
  s.factorizations = sum_.factorizations;
  s.krylov_iterations = sum_.krylov_iterations;
  s.residual_evaluations = sum_.residual_evaluations;
  s.wall_seconds = std::chrono::duration<double>(Clock::now() - t0_).count();
  target_.report(s);
}

// The force residual's progress over the increment: its first value, and the iterations
// since it was last halved.
void NewtonRun::record_progress() {
  const double r = rep_.max_force_residual;
  if (inc_.start_residual < 0.0) inc_.start_residual = r;
  if (r < 0.5 * inc_.best) {
    inc_.best = r;
    inc_.since_best = 0;
  } else {
    ++inc_.since_best;
  }
}

bool NewtonRun::stop(Termination t, const std::string& message) {
  sum_.termination = t;
  sum_.message = message;
  failed_ = true;
  return true;
}

bool NewtonRun::first_iteration() const { return sum_.iterations == 1 && inc_.index == 1; }

bool NewtonRun::interrupted() {
  if (!target_.interrupt_requested()) return false;
  return stop(Termination::Interrupted, "interrupted");
}

bool NewtonRun::non_finite() {
  const std::string runaway = runaway_check(p_, rep_, 0.0, sum_.iterations);
  if (runaway.empty()) return false;
  return stop(Termination::NumericalFailure, "numerical failure at Newton " + runaway);
}

bool NewtonRun::statuses_unsettled() {
  if (inc_.passes <= opt_.max_status_passes) return false;
  return stop(Termination::NoConvergence,
              "stick/slip statuses did not settle in " + std::to_string(opt_.max_status_passes) +
                  " passes (increment " + std::to_string(inc_.index) + ")");
}

// Five iterations without halving the residual, within 20x the round-off floor of the
// positions: as good as double precision allows.
bool NewtonRun::at_round_off_floor() {
  if (!(inc_.since_best >= 5 && rep_.max_force_residual < 20.0 * model_.round_off_floor() &&
        rep_.stress_error < 1e-7))
    return false;
  sum_.round_off_limited = true;
  return stop(Termination::NoConvergence,
              "stopped at the round-off floor: force residual " + fmt(rep_.max_force_residual) +
                  " P a^2, floor " + fmt(model_.round_off_floor()) + " P a^2 (ulp of the positions)");
}

// A stall far from the round-off floor: `auto` then relaxes further by DEM.
bool NewtonRun::stalled() {
  if (inc_.since_best < opt_.stall_iterations) return false;
  return stop(Termination::NoConvergence,
              "stalled: the force residual (" + fmt(rep_.max_force_residual) +
                  " P a^2) was not halved in " + std::to_string(opt_.stall_iterations) +
                  " iterations (increment " + std::to_string(inc_.index) + ")");
}

// Ends the run as not settled (NewtonSummary::not_settled), the residual's progress over
// the increment in the message.
bool NewtonRun::stop_not_settled() {
  sum_.not_settled = true;
  return stop(Termination::NoConvergence,
              "the network is not settled: force residual " + fmt(rep_.max_force_residual) +
                  " P a^2 after " + std::to_string(inc_.iterations) + " iterations, from " +
                  fmt(inc_.start_residual) + " (increment " + std::to_string(inc_.index) + ")");
}

// The residual has not fallen below settle_ratio times its start after settle_iterations:
// the network is still rearranging.
bool NewtonRun::not_settled() {
  if (!(inc_.iterations >= opt_.settle_iterations &&
        !(rep_.max_force_residual < opt_.settle_ratio * inc_.start_residual)))
    return false;
  return stop_not_settled();
}

// The steps lead away into a rearrangement: the residual exceeds divergence_ratio times
// its start (taken at least as the tolerance and 100x the round-off floor).
bool NewtonRun::diverging() {
  if (!(opt_.divergence_ratio > 0.0 && inc_.iterations >= 2 &&
        rep_.max_force_residual >
            opt_.divergence_ratio * std::max({inc_.start_residual, 100.0 * model_.round_off_floor(),
                                              opt_.tol_force})))
    return false;
  return stop_not_settled();
}

bool NewtonRun::out_of_iterations() {
  if (inc_.iterations < opt_.max_iterations) return false;
  return stop(Termination::NoConvergence,
              "no convergence in " + std::to_string(opt_.max_iterations) + " iterations (increment " +
                  std::to_string(inc_.index) + ", force residual " + fmt(rep_.max_force_residual) +
                  " P a^2)");
}

// mu = 0, first iteration: the stiffness has negative curvature at the start (no shift 0
// factorisation); a rearrangement is under way, which damped dynamics or FIRE do far more
// cheaply than shifted Newton steps.
bool NewtonRun::declined_unsettled_start(const StepOutcome& step) {
  if (step.accepted || step.factorized || frictional_ || !first_iteration() ||
      opt_.allow_unsettled_start)
    return false;
  sum_.not_settled = true;
  return stop(Termination::NoConvergence,
              "the network is not settled: its stiffness has negative curvature at the start "
              "(a rearrangement is under way; relax further with dem or fire first)");
}

// No shift gives a descent step. Within 20x the round-off floor of the positions (as for
// at_round_off_floor) that is round-off; anywhere above it the network has a mode it
// cannot relax by small steps (a D state at n = 4000, 100 kPa, once stopped at 3.8e-9, 380x
// its floor, on a grain whose three sticking contacts let it roll: that must hand back to
// DEM, not pass for converged).
bool NewtonRun::no_descent_step(const StepOutcome& step) {
  if (step.accepted) return false;
  model_.evaluate(p_, false);
  ++sum_.residual_evaluations;
  const EquilibriumReport r = model_.report();
  if (step.factorized && r.max_force_residual < 20.0 * model_.round_off_floor() &&
      r.stress_error < 1e-7) {
    sum_.round_off_limited = true;
    return stop(Termination::NoConvergence,
                "line search stalled at force residual " + fmt(r.max_force_residual) +
                    " P a^2, stress error " + fmt(r.stress_error) + " (round-off level, floor " +
                    fmt(model_.round_off_floor()) + " P a^2)");
  }
  sum_.lost_rigidity = true;
  return stop(Termination::NumericalFailure,
              std::string("network lost rigidity: ") +
                  (step.factorized ? "no descent step" : "singular stiffness matrix") +
                  " even with a Levenberg-Marquardt shift (increment " + std::to_string(inc_.index) +
                  ", force residual " + fmt(r.max_force_residual) + " P a^2)");
}

void NewtonRun::finish() {
  p_.pressure = target_.pressure;
  sum_.residual = model_.report();
  sum_.round_off_floor = model_.round_off_floor();
  sum_.sliding = model_.sliding();
  if (!failed_) {
    sum_.termination = Termination::Converged;
    sum_.message = "converged: force residual " + fmt(sum_.residual.max_force_residual) +
                   " P a^2, stress error " + fmt(sum_.residual.stress_error) + " in " +
                   std::to_string(sum_.iterations) + " iterations, " +
                   std::to_string(sum_.increments) + " increment(s)";
  }
  sum_.wall_seconds = std::chrono::duration<double>(Clock::now() - t0_).count();
}

}  // namespace granpack
