// The step of one Newton iteration (newton_run.hpp): assemble K~ at the iterate, solve
// (K~ + lambda) dq~ = f~ for Levenberg-Marquardt shifts lambda from the carried one up,
// bound the step (trust region) and backtrack along it until the merit decreases.
#include <algorithm>
#include <cmath>

#include "newton/forcing_term.hpp"
#include "newton/newton_run.hpp"

namespace granpack {

// One iteration's step. False when no step could be taken (the run then stops).
bool NewtonRun::take_step() {
  ++inc_.iterations;
  ++sum_.iterations;
  assemble();
  const StepOutcome step = shifted_newton_step();
  if (step.accepted) adapt_shift(step);
  if (declined_unsettled_start(step) || no_descent_step(step)) return false;
  inc_.last_step = step.length;
  last_step_ = step;
  return true;
}

void NewtonRun::assemble() {
  const auto ta = Clock::now();
  model_.evaluate(p_, true);
  sum_.assembly_seconds += std::chrono::duration<double>(Clock::now() - ta).count();
  ++sum_.residual_evaluations;
  f_ = model_.residual();
  // Merit of the line search. mu = 0: the enthalpy H = W_el + P Omega itself (f = -dH/dq,
  // and the shift makes K + lambda I positive definite, so every step is a descent
  // direction of H: saddles and contacts at h -> 0, where |f|^2 has stationary points that
  // are no equilibria, do not stall it); H's round-off, eps (W_el + P Omega), is tolerated.
  // Close to equilibrium (force residual < 1e-6 P a^2) H's changes sink into its round-off
  // while the Newton step still divides |f| by orders of magnitude: |f~|^2 / 2 then, as
  // for mu > 0 (no potential).
  enthalpy_merit_ = !frictional_ && rep_.max_force_residual > 1e-6;
  const double H0 = model_.elastic_energy() + model_.pressure() * p_.cell.volume();
  enthalpy_tol_ = 64.0 * 1e-16 *
                  (std::abs(model_.elastic_energy()) + model_.pressure() * p_.cell.volume());
  merit0_ = enthalpy_merit_ ? H0 : 0.5 * f_.squaredNorm();
  diag_scale_ = model_.stiffness().diagonal().cwiseAbs().mean();
}

// Forcing term of the inexact Newton (forcing_term.hpp); fnorm_prev < 0 at an increment's
// start. The last step's linear residual may reach kTerminalForcing tol_force P a^2 in
// |f~|_2: every component of f~ is then within the stopping test (each is a force, N:
// f_theta / a is a moment in P a^3 units, the cell's is (L/a)^2 x the stress error).
// Without that bound, at n = 4000 (D at 10 -> 31.6 MPa, ~950 contacts sliding) the last
// step from 1.4e-10 P a^2 asked eta = 1.3e-8: 333 of the run's 397 GMRES iterations and a
// factorisation, for a residual of 1.6e-13.
void NewtonRun::set_forcing_term(StepOutcome& step) {
  const double fnorm = f_.norm();
  const double terminal =
      kTerminalForcing * opt_.tol_force * model_.pressure() * diameter_ * diameter_;
  step.forcing_term =
      opt_.inexact ? forcing_term(fnorm, inc_.fnorm_prev, terminal, kMaxForcing) : 1e-10;
  inc_.fnorm_prev = fnorm;
  solver_.set_krylov_tolerance(step.forcing_term);
}

// Levenberg-Marquardt shift lambda = rel mean|diag K~|, adapted across iterations (lm_):
// within an iteration a shift gets kShortBacktracks halvings before the next (x100, at
// most kMaxShift) is tried; kMaxShift gets max_backtracks. Soft modes (eigenvalues <<
// lambda) are damped instead of producing huge Newton steps along which the line search
// crawls.
StepOutcome NewtonRun::shifted_newton_step() {
  StepOutcome step;
  set_forcing_term(step);
  // Step bound (trust region): |y| <= mean overlap, a|theta| <= rotation_step_bound x
  // mean overlap, L|e| <= h L/a.
  hbar_ = std::max(model_.mean_overlap(), 1e-12 * diameter_);
  const long krylov_before = solver_.krylov_iterations();
  const long factors_before = solver_.factorizations();
  for (double shift = lm_, last = -1.0; last < kMaxShift;
       last = shift, shift = shift == 0.0 ? 1e-10 : std::min(kMaxShift, 100.0 * shift)) {
    if (!solve_shifted(shift)) {
      // mu = 0 from a state that has not settled at this pressure: see
      // declined_unsettled_start.
      if (!frictional_ && shift == 0.0 && first_iteration() && !opt_.allow_unsettled_start) break;
      continue;
    }
    step.factorized = true;
    bool rotation_bounded = false;
    const double cap = step_bound(rotation_bounded);
    sum_.rotation_bounded_steps += rotation_bounded;
    model_.save(p_, snap_);
    if (line_search(shift, cap, step)) {
      step.cap = cap;
      step.rotation_bounded = rotation_bounded;
      break;
    }
  }
  step.krylov_iterations = solver_.krylov_iterations() - krylov_before;
  step.factorizations = solver_.factorizations() - factors_before;
  return step;
}

// dq~ = (K~ + shift mean|diag K~|)^-1 f~; false when the shifted matrix is singular (or
// not positive definite, mu = 0).
bool NewtonRun::solve_shifted(double shift) {
  const auto tl = Clock::now();
  const bool ok = solver_.solve(model_.stiffness(), f_, shift * diag_scale_, symmetric_, dq_,
                                &model_.preconditioner_stiffness());
  sum_.linear_seconds += std::chrono::duration<double>(Clock::now() - tl).count();
  sum_.factorization_seconds = solver_.factorization_seconds();
  sum_.factorizations = solver_.factorizations();
  sum_.krylov_iterations = solver_.krylov_iterations();
  sum_.stagnated_solves = solver_.stagnated_solves();
  sum_.linear_solver = solver_.backend();
  return ok;
}

// The largest t <= 1 that keeps t dq~ within the step bound; rotation_bounded when a
// rotation set it.
double NewtonRun::step_bound(bool& rotation_bounded) {
  // Largest translation |y| and rotation |a theta| of the step (both in m).
  double step_max = 0.0, rotation_max = 0.0;
  for (int k = 0; k < p_.size(); ++k) {
    const int ty = model_.translation_dof(k), tr = model_.rotation_dof(k);
    for (int c = 0; ty >= 0 && c < 3; ++c) step_max = std::max(step_max, std::abs(dq_[ty + c]));
    for (int c = 0; tr >= 0 && c < 3; ++c)
      rotation_max = std::max(rotation_max, std::abs(dq_[tr + c]));
  }
  double cap = step_max > hbar_ ? hbar_ / step_max : 1.0;
  const double rotation_limit = opt_.rotation_step_bound * hbar_;
  rotation_bounded = rotation_max * cap > rotation_limit;
  if (rotation_bounded) cap = rotation_limit / rotation_max;
  const int nd = model_.dofs();
  for (int q = nd - 3; q < nd; ++q) {
    const double lim = hbar_ * p_.cell.length[q - (nd - 3)] / diameter_;
    if (std::abs(dq_[q]) * cap > lim) {
      cap = lim / std::abs(dq_[q]);
      rotation_bounded = false;  // the cell's bound is the tighter one
    }
  }
  return cap;
}

// Backtracking (halving) from t = cap until the merit decreases (sufficient_decrease);
// the iterate is left at the accepted t, or restored.
bool NewtonRun::line_search(double shift, double cap, StepOutcome& step) {
  double t = cap;
  const int backtracks = shift >= kMaxShift ? opt_.max_backtracks : kShortBacktracks;
  for (int b = 0; b <= backtracks; ++b) {
    model_.apply_step(p_, dq_, t);
    model_.evaluate(p_, false);
    ++sum_.residual_evaluations;
    if (sufficient_decrease(t)) {
      step.accepted = true;
      step.length = t;  // capped steps count as short: the shift damps the soft mode
      step.shift = shift;
      if (target_.on_iteration)
        step.linear_residual = (model_.stiffness() * dq_ - f_).norm() / f_.norm();
      return true;
    }
    model_.restore(p_, snap_);
    t *= 0.5;
  }
  return false;
}

// Armijo: |f~(q + t d)|^2 <= (1 - 2 c t) |f~(q)|^2, or for the enthalpy merit
// H(q + t d) <= H(q) - c t f~.d (+ H's round-off).
bool NewtonRun::sufficient_decrease(double t) const {
  if (!enthalpy_merit_) {
    const double phi = 0.5 * model_.residual().squaredNorm();
    return std::isfinite(phi) && phi <= (1.0 - 2.0 * opt_.armijo * t) * merit0_;
  }
  const double H = model_.elastic_energy() + model_.pressure() * p_.cell.volume();
  return std::isfinite(H) && f_.dot(dq_) > 0.0 &&
         H <= merit0_ - opt_.armijo * t * f_.dot(dq_) + enthalpy_tol_;
}

// A step shorter than 1/2 of the Newton step (backtracked, or cut by the step bound: a
// soft mode) raises the shift tenfold for the next iteration, a full step lowers it
// tenfold (to 0 below 1e-11).
void NewtonRun::adapt_shift(const StepOutcome& step) {
  lm_ = step.length >= 0.5 ? (step.shift * 0.1 < 1e-11 ? 0.0 : step.shift * 0.1)
                           : std::min(kMaxShift, 10.0 * std::max(step.shift, 1e-10));
}

}  // namespace granpack
