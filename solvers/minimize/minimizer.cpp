#include "minimize/minimizer.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "model/errors.hpp"
#include "quasistatic/network_model.hpp"

#ifdef GRANPACK_HAVE_NLOPT
#include <nlopt.h>
#endif

namespace granpack {

bool have_nlopt() {
#ifdef GRANPACK_HAVE_NLOPT
  return true;
#else
  return false;
#endif
}

void MinimizeOptions::validate() const {
  check_fields(*this, "MinimizeOptions");
  if (!(fire_dt_max >= fire_dt_start && fire_dt_min <= fire_dt_start))
    throw InputError("MinimizeOptions::fire_dt_max = " + shortest_number(fire_dt_max) +
                     ", fire_dt_min = " + shortest_number(fire_dt_min) +
                     ". Violated constraint: fire_dt_min <= fire_dt_start (" +
                     shortest_number(fire_dt_start) + ") <= fire_dt_max.");
}

namespace {

// The enthalpy in reduced variables, for both minimisers.
//   u = (xi_k / a, eta_a / a),   x_k = (1 + e) o xi_k,  L = (1 + e) o L0,  e_a = eta_a / L0_a
//   H~ = [W_el - W_el(start) + P Omega0 ((1+e_1)(1+e_2)(1+e_3) - 1)] / (P a^3)
//   dH~/d(xi_k/a) = -(1 + e) o F_k / (P a^2),  dH~/d(eta_a/a) = -Omega (sigma_aa - P) / (L_a P a^2)
// Subtracting the starting values keeps H~ of order one change per grain.
class Enthalpy {
 public:
  Enthalpy(Packing& p, double pressure, double skin)
      : p_(p), model_(p, pressure, skin), P_(pressure) {
    p.position_fine.clear();  // the minimisers move plain double positions and lengths
    p.cell.length_fine.setZero();
    model_.set_precise_geometry(false);
    a_ = p.mean_diameter();
    L0_ = p.cell.length;
    omega0_ = p.cell.volume();
    std::vector<char> all(p.size(), 1);
    model_.set_active(all, -1);  // every grain free: no pinned grain needed for descent
    model_.begin_increment(p);
    model_.evaluate(p, false);
    w0_ = model_.elastic_energy();
  }

  int size() const { return 3 * p_.size() + 3; }

  void start_point(double* u) const {
    for (int k = 0; k < p_.size(); ++k)
      for (int q = 0; q < 3; ++q) u[3 * k + q] = p_.position[k][q] / a_;
    for (int q = 0; q < 3; ++q) u[3 * p_.size() + q] = (p_.cell.length[q] - L0_[q]) / a_ * cell_scale_[q];
  }
  // Cell coordinates become s_a eta_a / a: s_a = sqrt(k_cell,a / k_contact) gives them the
  // curvature of a grain coordinate (preconditioning: the affine mode is ~n times stiffer,
  // and an unscaled first L-BFGS step overshoots it). Call before start_point.
  void set_cell_scale(const Vec3& s) { cell_scale_ = s; }

  // H~ at u; gradient into grad if not null.
  double operator()(const double* u, double* grad) {
    const int n = p_.size();
    Vec3 e, g;
    for (int q = 0; q < 3; ++q) {
      e[q] = u[3 * n + q] / cell_scale_[q] * a_ / L0_[q];
      g[q] = 1.0 + e[q];
    }
    for (int k = 0; k < n; ++k)
      p_.position[k] = g.cwiseProduct(Vec3(u[3 * k], u[3 * k + 1], u[3 * k + 2]) * a_);
    p_.cell.length = g.cwiseProduct(L0_);
    model_.evaluate(p_, false);
    ++evaluations_;
    const double unit_e = P_ * a_ * a_ * a_, unit_f = P_ * a_ * a_;
    const double dvol = e[0] + e[1] + e[2] + e[0] * e[1] + e[1] * e[2] + e[0] * e[2] +
                        e[0] * e[1] * e[2];
    const double H = (model_.elastic_energy() - w0_ + P_ * omega0_ * dvol) / unit_e;
    if (grad) {
      const Eigen::VectorXd& f = model_.residual();
      for (int k = 0; k < n; ++k)
        for (int q = 0; q < 3; ++q) grad[3 * k + q] = -g[q] * f[model_.translation_dof(k) + q] / unit_f;
      for (int q = 0; q < 3; ++q)  // a fixed cell: no gradient, so neither method moves it
        grad[3 * n + q] = fixed_cell_ ? 0.0 : -f[model_.cell_dof() + q] / unit_f / cell_scale_[q];
    }
    return H;
  }

  const EquilibriumReport& report() const { return model_.report(); }
  bool converged(double tol) const {
    return report().max_force_residual < tol && (fixed_cell_ || report().stress_error < tol);
  }
  // Hold the cell (relax --strain): H~ = W_el~ + const, the stress is what the cell gives.
  void set_fixed_cell(bool on) { fixed_cell_ = on; }
  long evaluations() const { return evaluations_; }
  NetworkModel& model() { return model_; }
  double diameter() const { return a_; }
  const Vec3& start_length() const { return L0_; }

  // Typical contact stiffness K_N(mean overlap) in reduced units (P a^2 per a), and the
  // affine stiffness of the cell coordinates in the same units.
  void stiffness_scales(double& k_contact, Vec3& k_cell) {
    const ContactForces cf = model_.contact_forces();
    const double modulus = p_.material.effective_modulus();
    k_contact = 0.0;
    k_cell.setZero();
    for (std::size_t c = 0; c < cf.size(); ++c) {
      const int i = cf.i[c], j = cf.j[c];
      const double rs = p_.radius[i] * p_.radius[j] / (p_.radius[i] + p_.radius[j]);
      const double k = modulus * std::sqrt(rs * cf.overlap[c]) * a_ / (P_ * a_ * a_);
      const double d = p_.radius[i] + p_.radius[j] - cf.overlap[c];
      k_contact += k;
      for (int q = 0; q < 3; ++q) {
        const double rn = d * cf.normal[c][q] * cf.normal[c][q];
        k_cell[q] += k * rn * rn / (p_.cell.length[q] * p_.cell.length[q]);
      }
    }
    if (cf.size()) k_contact /= cf.size();
  }

 private:
  Packing& p_;
  NetworkModel model_;
  double P_, a_, omega0_, w0_;
  Vec3 L0_;
  Vec3 cell_scale_ = Vec3::Ones();
  long evaluations_ = 0;
  bool fixed_cell_ = false;
};

std::string fmt(double v) { return format_number(v, 3); }

// The progress report of a minimiser: its iterations so far and the residuals.
void report_progress(const SolveTarget& target, IterationSource source, long iterations,
                     const Enthalpy& h) {
  if (!target.on_iteration) return;
  IterationSummary s;
  s.source = source;
  s.iteration = iterations;
  s.residual = h.report();
  target.report(s);
}

#ifdef GRANPACK_HAVE_NLOPT
struct LbfgsContext {
  Enthalpy* h;
  const MinimizeOptions* o;
  const SolveTarget* target;
  nlopt_opt opt;
  std::chrono::steady_clock::time_point t0, last_progress;
  bool converged = false, interrupted = false, timed_out = false;
  std::vector<double> converged_point;  // NLopt returns its lowest H, not this point
};

double lbfgs_objective(unsigned, const double* u, double* grad, void* data) {
  auto* c = static_cast<LbfgsContext*>(data);
  const double H = (*c->h)(u, grad);
  const double tol = c->o->tol_force;
  if (c->h->converged(tol)) {
    c->converged = true;
    c->converged_point.assign(u, u + c->h->size());
    nlopt_force_stop(c->opt);
  }
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - c->last_progress).count() >= c->o->progress_seconds) {
    c->last_progress = now;
    report_progress(*c->target, IterationSource::Lbfgs, c->h->evaluations(), *c->h);
    if (c->target->interrupt_requested()) {
      c->interrupted = true;
      nlopt_force_stop(c->opt);
    }
  }
  if (c->o->max_seconds > 0.0 &&
      std::chrono::duration<double>(now - c->t0).count() > c->o->max_seconds) {
    c->timed_out = true;
    nlopt_force_stop(c->opt);
  }
  return H;
}
#endif

void run_lbfgs(Enthalpy& h, const MinimizeOptions& o, const SolveTarget& target,
               MinimizeSummary& s) {
#ifdef GRANPACK_HAVE_NLOPT
  const int dim = h.size();
  std::vector<double> u(dim);
  double k_contact = 0.0;
  Vec3 k_cell;
  h.stiffness_scales(k_contact, k_cell);
  if (k_contact > 0.0 && (k_cell.array() > 0.0).all())
    h.set_cell_scale((k_cell / k_contact).cwiseSqrt());
  h.start_point(u.data());
  LbfgsContext c;
  c.h = &h;
  c.o = &o;
  c.target = &target;
  c.opt = nlopt_create(NLOPT_LD_LBFGS, dim);
  c.t0 = c.last_progress = std::chrono::steady_clock::now();
  nlopt_set_min_objective(c.opt, lbfgs_objective, &c);
  nlopt_set_vector_storage(c.opt, o.lbfgs_memory);
  nlopt_set_maxeval(c.opt, static_cast<int>(std::min<long>(o.max_iterations, 2'000'000'000L)));
  nlopt_set_ftol_rel(c.opt, 0.0);
  nlopt_set_xtol_rel(c.opt, 0.0);
  // The first trial step: of the order of the mean overlap (reduced units).
  std::vector<double> dx(dim, std::max(h.model().mean_overlap(), 1e-12 * h.diameter()) / h.diameter());
  nlopt_set_initial_step(c.opt, dx.data());
  double fmin = 0.0;
  const nlopt_result res = nlopt_optimize(c.opt, u.data(), &fmin);
  nlopt_destroy(c.opt);
  // NLopt returns the point of lowest H it saw; the converged one is wanted if any. Then
  // evaluate there so that the packing is in that state.
  if (c.converged) u = c.converged_point;
  h(u.data(), nullptr);
  if (h.converged(o.tol_force)) {
    s.termination = Termination::Converged;
    s.message = "converged";
  } else if (c.interrupted) {
    s.termination = Termination::Interrupted;
    s.message = "interrupted";
  } else {
    s.termination = Termination::NoConvergence;
    s.message = c.timed_out ? "time budget used up"
                            : std::string("NLopt stopped (code ") + std::to_string(res) + ")";
  }
#else
  throw InputError("solver = 'lbfgs': not available (built without NLopt); use fire");
#endif
}

// FIRE 2.0 (Guenole et al. 2020, algorithm 2: semi-implicit Euler, initial delay) on the
// reduced coordinates u of Enthalpy, with masses 1 for the grains and the cell's from its
// stiffness.
class Fire {
 public:
  Fire(Enthalpy& h, const MinimizeOptions& o) : h_(h), o_(o) {
    const int dim = h.size();
    const int n = (dim - 3) / 3;
    u_.resize(dim);
    g_.resize(dim);
    v_ = Eigen::VectorXd::Zero(dim);
    inv_mass_ = Eigen::VectorXd::Ones(dim);
    h.start_point(u_.data());
    h(u_.data(), g_.data());
    // Time unit: sqrt(m / k) with k the typical contact stiffness (grain mass 1 in reduced
    // units); the cell coordinates get the mass that gives them the same frequency.
    double k_contact = 0.0;
    Vec3 k_cell;
    h.stiffness_scales(k_contact, k_cell);
    if (!(k_contact > 0.0)) k_contact = 1.0;
    const double k_grain = k_contact * 4.0;  // ~ z/3 contacts per direction, z ~ 6 (RCP) to 12
    for (int q = 0; q < 3; ++q) inv_mass_[3 * n + q] = k_cell[q] > 0.0 ? k_grain / k_cell[q] : 1.0;
    const double tau = 1.0 / std::sqrt(k_grain);
    dt_ = o.fire_dt_start * tau;
    dt_max_ = o.fire_dt_max * tau;
    dt_min_ = o.fire_dt_min * tau;
    alpha_ = o.fire_alpha;
    F_ = -g_;
  }

  // One step `it`; false (with the summary's termination and message) after too many
  // uphill steps in a row or at non-finite forces.
  bool step(long it, MinimizeSummary& s) {
    if (!adapt(it, s)) return false;
    v_ += dt_ * F_.cwiseProduct(inv_mass_);
    const double fn = F_.norm(), vn = v_.norm();
    if (fn > 0.0) v_ = (1.0 - alpha_) * v_ + (alpha_ * vn / fn) * F_;
    u_ += dt_ * v_;
    h_(u_.data(), g_.data());
    F_ = -g_;
    if (!std::isfinite(h_.report().max_force_residual)) {
      s.termination = Termination::NumericalFailure;
      s.message = "non-finite forces";
      return false;
    }
    return true;
  }

 private:
  // The power P = F.v: downhill (P > 0) after the delay, longer steps and less mixing;
  // uphill, shorter steps, the mixing reset, half a step back and the velocities zeroed
  // (the correction of FIRE 2.0).
  bool adapt(long it, MinimizeSummary& s) {
    const double power = F_.dot(v_);
    if (power > 0.0) {
      ++n_pos_;
      n_neg_ = 0;
      if (n_pos_ > o_.fire_delay) {
        dt_ = std::min(dt_ * o_.fire_inc, dt_max_);
        alpha_ *= o_.fire_alpha_dec;
      }
      return true;
    }
    n_pos_ = 0;
    ++n_neg_;
    if (n_neg_ > o_.fire_max_uphill) {
      s.termination = Termination::NoConvergence;
      s.message = "FIRE: too many uphill steps in a row";
      return false;
    }
    if (it >= o_.fire_delay) {
      dt_ = std::max(dt_ * o_.fire_dec, dt_min_);
      alpha_ = o_.fire_alpha;
    }
    u_ -= 0.5 * dt_ * v_;
    v_.setZero();
    return true;
  }

  Enthalpy& h_;
  const MinimizeOptions& o_;
  Eigen::VectorXd u_, v_, g_, inv_mass_, F_;
  double dt_ = 0.0, dt_max_ = 0.0, dt_min_ = 0.0, alpha_ = 0.0;
  long n_pos_ = 0, n_neg_ = 0;
};

void run_fire(Enthalpy& h, const MinimizeOptions& o, const SolveTarget& target,
              MinimizeSummary& s) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  auto last_progress = t0;
  Fire fire(h, o);
  for (long it = 0;; ++it) {
    if (h.converged(o.tol_force)) {
      s.termination = Termination::Converged;
      s.message = "converged";
      return;
    }
    if (it >= o.max_iterations) {
      s.termination = Termination::NoConvergence;
      s.message = "step budget used up";
      return;
    }
    const auto now = clock::now();
    if (std::chrono::duration<double>(now - last_progress).count() >= o.progress_seconds) {
      last_progress = now;
      report_progress(target, IterationSource::Fire, it, h);
      if (target.interrupt_requested()) {
        s.termination = Termination::Interrupted;
        s.message = "interrupted";
        return;
      }
      if (o.max_seconds > 0.0 && std::chrono::duration<double>(now - t0).count() > o.max_seconds) {
        s.termination = Termination::NoConvergence;
        s.message = "time budget used up";
        return;
      }
    }
    if (!fire.step(it, s)) return;
  }
}

}  // namespace

MinimizeSummary minimize_enthalpy(Packing& p, const MinimizeOptions& o, MinimizerKind kind,
                                  const SolveTarget& target) {
  const auto t0 = std::chrono::steady_clock::now();
  o.validate();
  target.validate();
  p.validate();
  if (p.material.friction > 0.0)
    throw InputError("solver = '" + std::string(kind == MinimizerKind::Lbfgs ? "lbfgs" : "fire") +
                     "' needs mu = 0 (friction = " + fmt(p.material.friction) +
                     "): with friction there is no enthalpy to minimise; use newton or auto");
  if (kind == MinimizerKind::Lbfgs && !have_nlopt())
    throw InputError("solver = 'lbfgs': not available (built without NLopt); use fire");
  for (int k = 0; k < p.size(); ++k) {
    p.velocity[k].setZero();
    p.angular_velocity[k].setZero();
  }
  p.cell.strain_rate.setZero();
  MinimizeSummary s;
  Enthalpy h(p, target.pressure, o.skin);
  h.set_fixed_cell(o.fixed_cell);
  if (kind == MinimizerKind::Lbfgs)
    run_lbfgs(h, o, target, s);
  else
    run_fire(h, o, target, s);
  h.model().commit(p);
  s.iterations = h.evaluations();
  s.residual = h.report();
  s.message += ": force residual " + fmt(s.residual.max_force_residual) + " P a^2, stress error " +
               fmt(s.residual.stress_error) + ", " + std::to_string(s.iterations) + " evaluations";
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace granpack
