#include "newton/newton_solver.hpp"

#include "common/runaway_guard.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "analysis/backbone.hpp"
#include "model/errors.hpp"
#include "quasistatic/bordered_solver.hpp"
#include "newton/forcing_term.hpp"
#include "quasistatic/network_model.hpp"

namespace granpack {

void NewtonOptions::validate() const {
  require_range("pressure", pressure, 0.0, INFINITY, false);
  require_range("tol_force", tol_force, 0.0, 1.0, false);
  require_range("max_iterations", max_iterations, 1.0, 1e6 + 1, true);
  require_range("refresh_krylov_iterations", refresh_krylov_iterations, 0.0, 1e6 + 1e-9, true);
  require_range("settle_iterations", settle_iterations, 1.0, 1e6 + 1, true);
  require_range("stall_iterations", stall_iterations, 1.0, 1e6 + 1, true);
  require_range("settle_ratio", settle_ratio, 0.0, 1.0 + 1e-12, false);
  if (divergence_ratio != 0.0) require_range("divergence_ratio", divergence_ratio, 1.0, INFINITY, false);
  require_range("rotation_step_bound", rotation_step_bound, 1.0, 1e300, true);
  require_range("max_status_passes", max_status_passes, 1.0, 1e6 + 1, true);
  require_range("increments_per_decade", increments_per_decade, 0.0, 1000.0 + 1e-12, false);
  require_range("max_backtracks", max_backtracks, 0.0, 61.0, true);
  require_range("armijo", armijo, 0.0, 0.5, false);
  require_range("skin", skin, 0.0, 1.0 + 1e-12, false);
  require_range("rattler_margin", rattler_margin, 0.0, 1.0 + 1e-12, false);
  require_range("rattler_load", rattler_load, 0.0, 1e300, true);
  require_range("backbone_threshold", backbone_threshold, 0.0, 1.0, true);
}

NewtonSolver::NewtonSolver(NewtonOptions options) : opt_(std::move(options)) {
  opt_.validate();
}

namespace {

// Halvings of the line search per Levenberg-Marquardt shift below the largest (t >= 1/32).
constexpr int kShortBacktracks = 5;
// Largest Levenberg-Marquardt shift, relative to mean |diag K~|.
constexpr double kMaxShift = 1e-2;
// Largest forcing term of the inexact Newton. Eisenstat-Walker's 0.1 doubled the Newton
// iterations of a frictional n = 4000 state (23 against 10, each a factorisation); 1e-3
// keeps 10 and cuts GMRES iterations 8x against solving to 1e-10 (docs/solvers.md).
constexpr double kMaxForcing = 1e-3;
// Fraction of the stopping tolerance left to the last step's linear residual (the rest
// is the margin for the step's nonlinear remainder).
constexpr double kTerminalForcing = 0.1;

bool converged(const EquilibriumReport& r, double tol, bool frictional) {
  return r.max_force_residual < tol && r.stress_error < tol &&
         (!frictional || r.max_moment_residual < tol);
}

std::string fmt(double v) { return format_number(v, 3); }

}  // namespace

NewtonSummary NewtonSolver::run(Packing& p) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  p.validate();
  NewtonSummary sum;
  const int n = p.size();
  const double P = opt_.pressure;
  const double a = p.mean_diameter();
  for (int k = 0; k < n; ++k) {
    p.velocity[k].setZero();
    p.angular_velocity[k].setZero();
  }
  p.cell.strain_rate.setZero();

  NetworkModel model(p, P, opt_.skin);
  BorderedSolver solver(opt_.linear_solver);
  solver.set_reuse_preconditioner(opt_.reuse_factors);
  solver.set_refresh_iterations(opt_.refresh_krylov_iterations);
  solver.set_single_precision_preconditioner(opt_.single_precision_preconditioner);
  // Inexact Newton accepts a stagnated GMRES solve that meets its loosest forcing term;
  // exact solves (NewtonOptions::inexact false) keep the strict bound.
  solver.set_stagnation_tolerance(opt_.inexact ? kMaxForcing : 1e-6);
  model.set_preconditioner_matrix(opt_.preconditioner);
  const bool frictional = model.frictional();
  const double mu = p.material.friction;
  const bool symmetric = !frictional;  // mu = 0: enthalpy Hessian
  model.set_return_mapping(frictional && !opt_.fixed_statuses);

  model.begin_increment(p);
  model.evaluate(p, false);
  ++sum.residual_evaluations;
  double P0 = model.mean_stress();
  if (!(P0 > 0.0)) P0 = P;
  const double decades = std::abs(std::log10(P / P0));
  const int n_inc =
      decades < 1e-6 ? 1 : std::max(1, static_cast<int>(std::ceil(decades * opt_.increments_per_decade - 1e-9)));

  double lm = 0.0;  // Levenberg-Marquardt shift carried from one iteration to the next
  double eta = 0.1, fnorm_prev = -1.0;  // forcing term (inexact Newton) and the last |f~|
  std::vector<char> active;
  std::vector<int> degree;
  std::vector<double> load;  // largest normal force on each grain, N
  Eigen::VectorXd dq;
  NetworkModel::Snapshot snap;

  // Backbone of the current contacts (every touching pair counts); rattlers are moved
  // out of contact. Returns true when grains moved or the unknowns changed.
  auto update_active = [&]() {
    const ContactForces cf = model.contact_forces();
    BackboneOptions bo;
    bo.relative_threshold = opt_.backbone_threshold;
    const Backbone bb = find_backbone(cf, n, mu, bo);
    // With a threshold, the backbone of every touching contact too: a grain that only the
    // threshold's cascade makes a rattler (its weak contacts left out, its neighbours then
    // too few) may still carry up to rattler_load <N>; freeing it would throw that load on
    // its neighbours. It is freed only if it is weak itself.
    Backbone every;
    if (opt_.backbone_threshold > 0.0) {
      BackboneOptions all = bo;
      all.relative_threshold = 0.0;
      every = find_backbone(cf, n, mu, all);
    }
    active.assign(n, 0);
    degree.assign(n, 0);
    load.assign(n, 0.0);
    double mean_force = 0.0;
    for (std::size_t c = 0; c < cf.size(); ++c) {
      ++degree[cf.i[c]];
      ++degree[cf.j[c]];
      load[cf.i[c]] = std::max(load[cf.i[c]], cf.normal_force[c]);
      load[cf.j[c]] = std::max(load[cf.j[c]], cf.normal_force[c]);
      mean_force += cf.normal_force[c];
    }
    if (!cf.i.empty()) mean_force /= static_cast<double>(cf.i.size());
    int pinned = -1;
    int loaded = 0;
    for (int k = 0; k < n; ++k) {
      active[k] = !bb.is_rattler[k];
      const bool weak_only = opt_.backbone_threshold > 0.0 && !every.is_rattler[k];
      const double free_limit = weak_only ? opt_.backbone_threshold : opt_.rattler_load;
      if (!active[k] && load[k] > free_limit * mean_force) {
        active[k] = 1;  // a loaded "rattler": kept as an unknown (see rattler_load)
        ++loaded;
      }
      if (active[k] && (pinned < 0 || degree[k] > degree[pinned])) pinned = k;
    }
    bool moved = false;
    const double margin = opt_.rattler_margin * std::max(model.mean_overlap(), 1e-12 * a);
    for (int k = 0; k < n; ++k)
      if (!active[k] && degree[k] > 0) {
        // One that cannot be moved out of contact (caged) stays an unknown: nothing else
        // would balance its contacts.
        if (model.free_grain(p, k, margin)) {
          moved = true;
        } else {
          active[k] = 1;
          ++loaded;
        }
      }
    sum.rattlers = bb.n_rattlers - loaded;
    if (active == model.active()) return moved;
    model.set_active(active, pinned);
    return true;
  };

  auto finish = [&](Termination t, const std::string& msg) {
    sum.termination = t;
    sum.message = msg;
  };

  bool failed = false;
  for (int inc = 1; inc <= n_inc && !failed; ++inc) {
    const double Pk = inc == n_inc ? P : P0 * std::pow(P / P0, static_cast<double>(inc) / n_inc);
    ++sum.increments;
    if (inc > 1) model.begin_increment(p);
    model.set_pressure(Pk);
    // Affine predictor: the mean overlap scales as P^(2/3) (Hertz).
    model.predict_pressure(p, Pk);
    ++sum.residual_evaluations;

    int iterations = 0;
    long passes = 0;
    fnorm_prev = -1.0;             // forcing terms restart with each increment
    double start_residual = -1.0;  // force residual at the increment's first iterate
    bool frozen = false;           // statuses frozen after a semi-smooth stall
    double best = INFINITY;        // lowest force residual of the increment so far
    int since_best = 0;            // iterations since it was halved
    model.set_return_mapping(frictional && !opt_.fixed_statuses);
    double last_step = 1.0;  // accepted line-search step of the last iteration
    for (;;) {
      if (opt_.interrupted && opt_.interrupted()) {
        finish(Termination::Interrupted, "interrupted");
        failed = true;
        break;
      }
      model.evaluate(p, false);
      ++sum.residual_evaluations;
      if (update_active()) {
        model.evaluate(p, false);
        ++sum.residual_evaluations;
      }
      const EquilibriumReport rep = model.report();
      if (const std::string runaway = runaway_check(p, rep, 0.0, sum.iterations); !runaway.empty()) {
        finish(Termination::NumericalFailure, "numerical failure at Newton " + runaway);
        failed = true;
        break;
      }
      const bool done = converged(rep, opt_.tol_force, frictional);
      // Semi-smooth stall: contacts that slid to equilibrium sit exactly on the Coulomb
      // cone, where the return-mapped residual has a kink and Newton's steps shrink
      // (line search < 1e-2) short of the tolerance. The statuses the return mapping
      // found here are then frozen for the rest of the increment: a smooth residual,
      // quadratic convergence, and the consistency check below flips any contact that
      // ends beyond its status's dead band.
      if (frictional && !opt_.fixed_statuses && !frozen && last_step < 1e-2 &&
          rep.max_force_residual < 1e-6) {
        model.set_return_mapping(false);
        frozen = true;
      }
      // Return mapping once the iterate is close (fewer passes than waiting for full
      // convergence), when the line search makes poor progress (a slip contact whose
      // trial force passes through zero makes the fixed-status residual discontinuous),
      // and always once more at convergence.
      if (frictional && (done || rep.max_force_residual < 1e-6 || last_step < 0.1)) {
        const int changed = model.update_statuses();
        last_step = 1.0;
        if (changed > 0) {
          fnorm_prev = -1.0;  // a new residual function: restart the forcing terms
          ++passes;
          ++sum.status_passes;
          if (passes > opt_.max_status_passes) {
            finish(Termination::NoConvergence,
                   "stick/slip statuses did not settle in " + std::to_string(opt_.max_status_passes) +
                       " passes (increment " + std::to_string(inc) + ")");
            failed = true;
            break;
          }
          continue;
        }
      }
      if (opt_.log) {
        char line[320];
        double slip_min = 0.0, stick_max = 0.0;
        if (frictional) model.status_margins(slip_min, stick_max);
        std::snprintf(line, sizeof line,
                      "newton inc %d/%d it %d: |F| %.3e P a^2, |M| %.3e, stress %.3e, "
                      "contacts %d, sliding %d (|T_tr|/muN: slip min %.3g, stick max %.3g), "
                      "rattlers %d, dofs %d",
                      inc, n_inc, iterations, rep.max_force_residual, rep.max_moment_residual,
                      rep.stress_error, model.touching(), model.sliding(), slip_min, stick_max,
                      sum.rattlers, model.dofs());
        opt_.log(line);
        // Where the largest residuals sit: a stall on a grain with few contacts, all sliding,
        // is a soft mode (its slip has no stiffness), one on a well-held grain is not
        // (docs/solvers.md, "Known limits").
        auto where = [&](const char* what, bool moment) {
          const NetworkModel::WorstGrain w = model.worst_grain(moment);
          if (w.grain < 0) return std::string();
          char b[120];
          std::snprintf(b, sizeof b, "%s grain %d (%d contacts, %d sliding%s)", what, w.grain,
                        w.contacts, w.sliding, w.unknown ? "" : ", not an unknown");
          return std::string(b);
        };
        std::string at = "  largest: " + where("|F| on", false);
        if (frictional) at += ", " + where("|M| on", true);
        opt_.log(at);
      }
      if (done) break;
      if (start_residual < 0.0) start_residual = rep.max_force_residual;
      if (rep.max_force_residual < 0.5 * best) {
        best = rep.max_force_residual;
        since_best = 0;
      } else if (++since_best >= 5 && rep.max_force_residual < 20.0 * model.round_off_floor() &&
                 rep.stress_error < 1e-7) {
        // Five iterations without halving the residual, within 20x the round-off floor
        // of the positions: as good as double precision allows.
        sum.round_off_limited = true;
        finish(Termination::NoConvergence,
               "stopped at the round-off floor: force residual " + fmt(rep.max_force_residual) +
                   " P a^2, floor " + fmt(model.round_off_floor()) + " P a^2 (ulp of the positions)");
        failed = true;
        break;
      }
      if (since_best >= opt_.stall_iterations) {
        finish(Termination::NoConvergence,
               "stalled: the force residual (" + fmt(rep.max_force_residual) + " P a^2) was not halved in " +
                   std::to_string(opt_.stall_iterations) + " iterations (increment " + std::to_string(inc) + ")");
        failed = true;
        break;
      }
      if ((iterations >= opt_.settle_iterations &&
           !(rep.max_force_residual < opt_.settle_ratio * start_residual)) ||
          (opt_.divergence_ratio > 0.0 && iterations >= 2 &&
           rep.max_force_residual >
               opt_.divergence_ratio *
                   std::max({start_residual, 100.0 * model.round_off_floor(), opt_.tol_force}))) {
        sum.not_settled = true;
        finish(Termination::NoConvergence,
               "the network is not settled: force residual " + fmt(rep.max_force_residual) +
                   " P a^2 after " + std::to_string(iterations) + " iterations, from " +
                   fmt(start_residual) + " (increment " + std::to_string(inc) + ")");
        failed = true;
        break;
      }
      if (iterations >= opt_.max_iterations) {
        finish(Termination::NoConvergence,
               "no convergence in " + std::to_string(opt_.max_iterations) +
                   " iterations (increment " + std::to_string(inc) + ", force residual " +
                   fmt(rep.max_force_residual) + " P a^2)");
        failed = true;
        break;
      }
      ++iterations;
      ++sum.iterations;
      const auto ta = clock::now();
      model.evaluate(p, true);
      sum.assembly_seconds += std::chrono::duration<double>(clock::now() - ta).count();
      ++sum.residual_evaluations;
      const Eigen::VectorXd f = model.residual();
      // Merit of the line search. mu = 0: the enthalpy H = W_el + P Omega itself (f =
      // -dH/dq, and the shift below makes K + lambda I positive definite, so every step is
      // a descent direction of H: saddles and contacts at h -> 0, where |f|^2 has
      // stationary points that are no equilibria, do not stall it); H's round-off,
      // eps (W_el + P Omega), is tolerated. Close to equilibrium (force residual < 1e-6
      // P a^2) H's changes sink into its round-off while the Newton step still divides
      // |f| by orders of magnitude: |f~|^2 / 2 then, as for mu > 0 (no potential).
      const bool enthalpy_merit = !frictional && rep.max_force_residual > 1e-6;
      const double H0 = model.elastic_energy() + model.pressure() * p.cell.volume();
      const double H_tol = 64.0 * 1e-16 * (std::abs(model.elastic_energy()) + model.pressure() * p.cell.volume());
      const double phi0 = enthalpy_merit ? H0 : 0.5 * f.squaredNorm();
      const SparseMatrix& K = model.stiffness();
      const double diag_scale = K.diagonal().cwiseAbs().mean();
      // Forcing term of the inexact Newton (forcing_term.hpp); fnorm_prev < 0 at an
      // increment's start. The last step's linear residual may reach kTerminalForcing
      // tol_force P a^2 in |f~|_2: every component of f~ is then within the stopping test
      // (each is a force, N: f_theta / a is a moment in P a^3 units, the cell's is (L/a)^2
      // x the stress error). Without that bound, at n = 4000 (D at 10 -> 31.6 MPa, ~950
      // contacts sliding) the last step from 1.4e-10 P a^2 asked eta = 1.3e-8: 333 of the
      // run's 397 GMRES iterations and a factorisation, for a residual of 1.6e-13.
      const double fnorm = f.norm();
      const double terminal = kTerminalForcing * opt_.tol_force * model.pressure() * a * a;
      eta = opt_.inexact ? forcing_term(fnorm, fnorm_prev, terminal, kMaxForcing) : 1e-10;
      fnorm_prev = fnorm;
      solver.set_krylov_tolerance(eta);
      // Step bound (trust region): |y| <= mean overlap, a|theta| <= rotation_step_bound x
      // mean overlap, L|e| <= h L/a.
      const double hbar = std::max(model.mean_overlap(), 1e-12 * a);
      const int nd = model.dofs();
      bool accepted = false;
      bool factorized = false;
      // Levenberg-Marquardt shift lambda = rel mean|diag K~|, adapted across iterations
      // (`lm`): a step shorter than 1/2 of the Newton step (backtracked, or cut by the step
      // bound: a soft mode) raises it tenfold for the next
      // iteration, a full step lowers it tenfold (to 0 below 1e-11). Within an iteration a
      // shift gets kShortBacktracks halvings before the next (x100, at most kMaxShift) is
      // tried; kMaxShift gets max_backtracks. Soft modes (eigenvalues << lambda) are damped
      // instead of producing huge Newton steps along which the line search crawls.
      double accepted_t = 0.0, accepted_shift = 0.0;
      const long krylov_before = solver.krylov_iterations();
      const long factors_before = solver.factorizations();
      for (double shift = lm, last = -1.0; last < kMaxShift;
           last = shift, shift = shift == 0.0 ? 1e-10 : std::min(kMaxShift, 100.0 * shift)) {
        const auto tl = clock::now();
        const bool ok = solver.solve(K, f, shift * diag_scale, symmetric, dq,
                                     &model.preconditioner_stiffness());
        sum.linear_seconds += std::chrono::duration<double>(clock::now() - tl).count();
        sum.factorization_seconds = solver.factorization_seconds();
        sum.factorizations = solver.factorizations();
        sum.krylov_iterations = solver.krylov_iterations();
        sum.stagnated_solves = solver.stagnated_solves();
        sum.linear_solver = solver.backend();
        if (!ok) {
          // mu = 0 from a state that has not settled at this pressure (first iteration of
          // the first increment): negative curvature means a rearrangement is under way,
          // which damped dynamics or FIRE do far more cheaply than shifted Newton steps.
          if (!frictional && shift == 0.0 && sum.iterations == 1 && inc == 1 && !opt_.allow_unsettled_start)
            break;
          continue;
        }
        factorized = true;
        // Largest translation |y| and rotation |a theta| of the step (both in m).
        double step_max = 0.0, rotation_max = 0.0;
        for (int k = 0; k < p.size(); ++k) {
          const int ty = model.translation_dof(k), tr = model.rotation_dof(k);
          for (int c = 0; ty >= 0 && c < 3; ++c)
            step_max = std::max(step_max, std::abs(dq[ty + c]));
          for (int c = 0; tr >= 0 && c < 3; ++c)
            rotation_max = std::max(rotation_max, std::abs(dq[tr + c]));
        }
        double cap = step_max > hbar ? hbar / step_max : 1.0;
        const double rotation_limit = opt_.rotation_step_bound * hbar;
        bool rotation_bounded = rotation_max * cap > rotation_limit;
        if (rotation_bounded) cap = rotation_limit / rotation_max;
        for (int q = nd - 3; q < nd; ++q) {
          const double lim = hbar * p.cell.length[q - (nd - 3)] / a;
          if (std::abs(dq[q]) * cap > lim) {
            cap = lim / std::abs(dq[q]);
            rotation_bounded = false;  // the cell's bound is the tighter one
          }
        }
        sum.rotation_bounded_steps += rotation_bounded;
        model.save(p, snap);
        double t = cap;
        const int backtracks = shift >= kMaxShift ? opt_.max_backtracks : kShortBacktracks;
        for (int b = 0; b <= backtracks; ++b) {
          model.apply_step(p, dq, t);
          model.evaluate(p, false);
          ++sum.residual_evaluations;
          bool decrease;
          if (!enthalpy_merit) {
            const double phi = 0.5 * model.residual().squaredNorm();
            decrease = std::isfinite(phi) && phi <= (1.0 - 2.0 * opt_.armijo * t) * phi0;
          } else {
            const double H = model.elastic_energy() + model.pressure() * p.cell.volume();
            decrease = std::isfinite(H) && f.dot(dq) > 0.0 &&
                       H <= phi0 - opt_.armijo * t * f.dot(dq) + H_tol;
          }
          if (decrease) {
            accepted = true;
            accepted_t = t;  // capped steps count as short: the shift damps the soft mode
            accepted_shift = shift;
            last_step = t;
            if (opt_.log && (t != 1.0 || shift != 0.0)) {
              char line[200];
              const double lin = (K * dq - f).norm() / f.norm();
              std::snprintf(line, sizeof line,
                            "  step %.3g (cap %.3g%s), shift %.1e, linear residual %.2e", t, cap,
                            rotation_bounded ? ", by a rotation" : "", shift, lin);
              opt_.log(line);
            }
            break;
          }
          model.restore(p, snap);
          t *= 0.5;
        }
        if (accepted) break;
      }
      if (opt_.log && solver.krylov_iterations() > krylov_before) {
        char line[160];
        std::snprintf(line, sizeof line,
                      "  linear: %ld GMRES iterations, %ld factorisation(s), forcing term %.2g",
                      solver.krylov_iterations() - krylov_before,
                      solver.factorizations() - factors_before, eta);
        opt_.log(line);
      }
      if (accepted)
        lm = accepted_t >= 0.5 ? (accepted_shift * 0.1 < 1e-11 ? 0.0 : accepted_shift * 0.1)
                               : std::min(kMaxShift, 10.0 * std::max(accepted_shift, 1e-10));
      if (opt_.log && last_step < 1e-3) {
        // Directional check of the stiffness along the Newton step (diagnostics only), at
        // the current iterate: the accepted one (within t < 1e-3 steps of where K was
        // assembled), differenced from its residual, not from f (that would count the step
        // t itself); with no step accepted, the restored iterate, whose residual is f.
        model.save(p, snap);
        const Eigen::VectorXd here = accepted ? model.residual() : f;
        const double eps = 1e-6 * hbar / std::max(dq.cwiseAbs().maxCoeff(), 1e-300);
        model.apply_step(p, dq, eps);
        model.evaluate(p, false);
        Eigen::VectorXd fd = (model.residual() - here) / eps;
        model.restore(p, snap);
        model.evaluate(p, false);
        const Eigen::VectorXd kd = -(K * dq);
        Eigen::Index worst;
        (fd - kd).cwiseAbs().maxCoeff(&worst);
        char line[200];
        std::snprintf(line, sizeof line, "  check: |fd - (-K d)| / |K d| = %.2e, worst dof %ld (%.3e vs %.3e), cell dof %d",
                      (fd - kd).norm() / kd.norm(), (long)worst, fd[worst], kd[worst], model.cell_dof());
        opt_.log(line);
      }
      if (!accepted && !factorized && !frictional && sum.iterations == 1 && inc == 1 &&
          !opt_.allow_unsettled_start) {
        sum.not_settled = true;
        finish(Termination::NoConvergence,
               "the network is not settled: its stiffness has negative curvature at the start "
               "(a rearrangement is under way; relax further with dem or fire first)");
        failed = true;
        break;
      }
      if (!accepted) {
        model.evaluate(p, false);
        ++sum.residual_evaluations;
        const EquilibriumReport r = model.report();
        // No shift gives a descent step. Within 20x the round-off floor of the positions
        // (as for the rule above), that is round-off; anywhere above it the network has a
        // mode it cannot relax by small steps (before 2026-12-20 any residual below 1e-7
        // counted as round-off: a D state at n = 4000, 100 kPa, stopped at 3.8e-9, 380x
        // its floor, on a grain whose three sticking contacts let it roll, and auto took
        // that for converged instead of handing back to DEM).
        if (factorized && r.max_force_residual < 20.0 * model.round_off_floor() &&
            r.stress_error < 1e-7) {
          sum.round_off_limited = true;
          finish(Termination::NoConvergence,
                 "line search stalled at force residual " + fmt(r.max_force_residual) +
                     " P a^2, stress error " + fmt(r.stress_error) + " (round-off level, floor " +
                     fmt(model.round_off_floor()) + " P a^2)");
        } else {
          sum.lost_rigidity = true;
          finish(Termination::NumericalFailure,
                 std::string("network lost rigidity: ") +
                     (factorized ? "no descent step" : "singular stiffness matrix") +
                     " even with a Levenberg-Marquardt shift (increment " +
                     std::to_string(inc) + ", force residual " + fmt(r.max_force_residual) +
                     " P a^2)");
        }
        failed = true;
        break;
      }
    }
    model.evaluate(p, false);
    ++sum.residual_evaluations;
    model.commit(p);
  }
  p.pressure = P;
  sum.residual = model.report();
  sum.round_off_floor = model.round_off_floor();
  sum.sliding = model.sliding();
  if (!failed) {
    finish(Termination::Converged,
           "converged: force residual " + fmt(sum.residual.max_force_residual) +
               " P a^2, stress error " + fmt(sum.residual.stress_error) + " in " +
               std::to_string(sum.iterations) + " iterations, " + std::to_string(sum.increments) +
               " increment(s)");
  }
  sum.wall_seconds = std::chrono::duration<double>(clock::now() - t0).count();
  return sum;
}

}  // namespace granpack
