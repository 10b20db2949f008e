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
  require_range("pressure", pressure, 0.0, INFINITY, false);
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
      for (int q = 0; q < 3; ++q) grad[3 * n + q] = -f[model_.cell_dof() + q] / unit_f / cell_scale_[q];
    }
    return H;
  }

  const EquilibriumReport& report() const { return model_.report(); }
  bool converged(double tol) const {
    return report().max_force_residual < tol && report().stress_error < tol;
  }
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
};

std::string fmt(double v) { return format_number(v, 3); }

#ifdef GRANPACK_HAVE_NLOPT
struct LbfgsContext {
  Enthalpy* h;
  const MinimizeOptions* o;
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
    if (c->o->progress) c->o->progress(c->h->evaluations(), c->h->report().max_force_residual);
    if (c->o->interrupted && c->o->interrupted()) {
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

void run_lbfgs(Enthalpy& h, const MinimizeOptions& o, MinimizeSummary& s) {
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

void run_fire(Enthalpy& h, const MinimizeOptions& o, MinimizeSummary& s) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  auto last_progress = t0;
  const int dim = h.size();
  const int n = (dim - 3) / 3;
  Eigen::VectorXd u(dim), v = Eigen::VectorXd::Zero(dim), g(dim), inv_mass = Eigen::VectorXd::Ones(dim);
  h.start_point(u.data());
  h(u.data(), g.data());
  // Time unit: sqrt(m / k) with k the typical contact stiffness (grain mass 1 in reduced
  // units); the cell coordinates get the mass that gives them the same frequency.
  double k_contact = 0.0;
  Vec3 k_cell;
  h.stiffness_scales(k_contact, k_cell);
  if (!(k_contact > 0.0)) k_contact = 1.0;
  const double k_grain = k_contact * 4.0;  // ~ z/3 contacts per direction, z ~ 6 (RCP) to 12
  for (int q = 0; q < 3; ++q) inv_mass[3 * n + q] = k_cell[q] > 0.0 ? k_grain / k_cell[q] : 1.0;
  const double tau = 1.0 / std::sqrt(k_grain);
  double dt = o.fire_dt_start * tau;
  const double dt_max = o.fire_dt_max * tau, dt_min = o.fire_dt_min * tau;
  double alpha = o.fire_alpha;
  long n_pos = 0, n_neg = 0;
  Eigen::VectorXd F = -g;
  for (long it = 0;; ++it) {
    if (h.converged(o.tol_force)) {
      s.termination = Termination::Converged;
      s.message = "converged";
      break;
    }
    if (it >= o.max_iterations) {
      s.termination = Termination::NoConvergence;
      s.message = "step budget used up";
      break;
    }
    const auto now = clock::now();
    if (std::chrono::duration<double>(now - last_progress).count() >= o.progress_seconds) {
      last_progress = now;
      if (o.progress) o.progress(it, h.report().max_force_residual);
      if (o.interrupted && o.interrupted()) {
        s.termination = Termination::Interrupted;
        s.message = "interrupted";
        break;
      }
      if (o.max_seconds > 0.0 && std::chrono::duration<double>(now - t0).count() > o.max_seconds) {
        s.termination = Termination::NoConvergence;
        s.message = "time budget used up";
        break;
      }
    }
    // FIRE 2.0, Guenole et al. 2020, algorithm 2 (semi-implicit Euler, initial delay).
    const double power = F.dot(v);
    if (power > 0.0) {
      ++n_pos;
      n_neg = 0;
      if (n_pos > o.fire_delay) {
        dt = std::min(dt * o.fire_inc, dt_max);
        alpha *= o.fire_alpha_dec;
      }
    } else {
      n_pos = 0;
      ++n_neg;
      if (n_neg > o.fire_max_uphill) {
        s.termination = Termination::NoConvergence;
        s.message = "FIRE: too many uphill steps in a row";
        break;
      }
      if (it >= o.fire_delay) {
        dt = std::max(dt * o.fire_dec, dt_min);
        alpha = o.fire_alpha;
      }
      u -= 0.5 * dt * v;  // step back half way: the correction of FIRE 2.0
      v.setZero();
    }
    v += dt * F.cwiseProduct(inv_mass);
    const double fn = F.norm(), vn = v.norm();
    if (fn > 0.0) v = (1.0 - alpha) * v + (alpha * vn / fn) * F;
    u += dt * v;
    h(u.data(), g.data());
    F = -g;
    if (!std::isfinite(h.report().max_force_residual)) {
      s.termination = Termination::NumericalFailure;
      s.message = "non-finite forces";
      break;
    }
  }
}

}  // namespace

MinimizeSummary minimize_enthalpy(Packing& p, const MinimizeOptions& o, MinimizerKind kind) {
  const auto t0 = std::chrono::steady_clock::now();
  o.validate();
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
  Enthalpy h(p, o.pressure, o.skin);
  if (kind == MinimizerKind::Lbfgs)
    run_lbfgs(h, o, s);
  else
    run_fire(h, o, s);
  h.model().commit(p);
  s.iterations = h.evaluations();
  s.residual = h.report();
  s.message += ": force residual " + fmt(s.residual.max_force_residual) + " P a^2, stress error " +
               fmt(s.residual.stress_error) + ", " + std::to_string(s.iterations) + " evaluations";
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace granpack
