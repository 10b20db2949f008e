#include "network/admissible_forces.hpp"

#include <Eigen/Sparse>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "model/errors.hpp"
#include "network/rigidity.hpp"

#ifdef GRANPACK_HAVE_IPOPT
#include <IpIpoptApplication.hpp>
#include <IpIpoptData.hpp>
#include <IpTNLP.hpp>
#endif

namespace granpack {

using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;

#ifdef GRANPACK_HAVE_IPOPT
namespace {

using Ipopt::Index;
using Ipopt::Number;

// The admissible set of admissible_forces.hpp as an Ipopt problem:
//   linear rows  A x = b;
//   cone rows    (mu > 0) one of two forms, tried in turn (AdmissibleForces::extremum):
//                squared mu^2 N^2 - |T|^2 >= 0: robust, but its gradient vanishes at the
//                apex N = T = 0 and its values are O(N^2), so Ipopt can stop short there
//                (D n = 150: a maximum 5e-3 <N> short, a contact outside its cone by 0.3 %);
//                hyperbolic mu^2 N - |T|^2 / N >= 0: concave, O(N), a gradient at the apex,
//                but 1/N^3 in its Hessian when a contact nears the apex (7 of 48 solves on
//                D n = 150 failed with it alone, review of 2026-12-20), and void for N < 0,
//                which Ipopt's slack safeguard can reach (slack_move = 0 for it);
//                mu N + eps - sqrt(|T|^2 + eps^2) >= 0 converged worse than both (D,
//                n = 1000: 381 s and no convergence);
//   bounds       N >= 0.
// Objective, one of
//   linear   sign x[target] (a bound of one force);
//   energy   sum_c wn_c (3/5) |N_c|^{5/3} + wt_c (T1_c^2 + T2_c^2) / 2 (min_energy_forces.hpp;
//            |N| because Ipopt relaxes N >= 0 by ~1e-8 with the squared cone: convex and C^1
//            through 0).
class AdmissibleNlp : public Ipopt::TNLP {
 public:
  AdmissibleNlp(const RowMatrix& A, const Eigen::VectorXd& b, const Eigen::VectorXd& start,
                int per_contact, double mu)
      : A_(A), b_(b), x0_(start), per_(per_contact), mu_(mu) {
    contacts_ = static_cast<int>(x0_.size()) / per_;
    cones_ = per_ == 3 ? contacts_ : 0;
  }
  void set_linear(int column, double sign) {
    energy_ = false;
    target_ = column;
    sign_ = sign;
    reset();
  }
  // The cone row's form: hyperbolic mu^2 N - |T|^2 / N, or squared mu^2 N^2 - |T|^2.
  void set_hyperbolic(bool on) { hyperbolic_ = on; }
  void set_energy(const Eigen::VectorXd& wn, const Eigen::VectorXd& wt) {
    energy_ = true;
    wn_ = wn;
    wt_ = wt;
    reset();
  }
  // Checked at every iteration: true stops the solve (USER_REQUESTED_STOP).
  void set_interrupt(std::function<bool()> interrupted) { interrupted_ = std::move(interrupted); }
  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number,
                             Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    return !(interrupted_ && interrupted_());
  }
  const Eigen::VectorXd& x() const { return x_; }
  const Eigen::VectorXd& equality_multipliers() const { return lambda_; }
  bool ok() const { return ok_; }
  int iterations() const { return iterations_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = static_cast<Index>(x0_.size());
    m = static_cast<Index>(A_.rows()) + cones_;
    nnz_jac = static_cast<Index>(A_.nonZeros()) + 3 * cones_;
    // The diagonal, and per cone the two (T, N) entries below it.
    nnz_h = static_cast<Index>(x0_.size()) + 2 * cones_;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    for (Index k = 0; k < n; ++k) {
      xl[k] = k % per_ == 0 ? 0.0 : -2e19;  // N >= 0; T free
      xu[k] = 2e19;
    }
    const Index rows = static_cast<Index>(A_.rows());
    for (Index r = 0; r < rows; ++r) gl[r] = gu[r] = b_[r];
    for (Index r = rows; r < m; ++r) {
      gl[r] = 0.0;
      gu[r] = 2e19;
    }
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    for (Index k = 0; k < n; ++k) x[k] = x0_[k];
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    if (!energy_) {
      f = sign_ * x[target_];
      return true;
    }
    f = scaled_complementary_energy(x, n, per_, wn_, wt_);
    return true;
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    for (Index k = 0; k < n; ++k) g[k] = 0.0;
    if (!energy_) {
      g[target_] = sign_;
      return true;
    }
    for (Index k = 0; k < n; ++k) {
      const int c = static_cast<int>(k) / per_;
      if (k % per_ == 0)
        g[k] = wn_[c] * std::copysign(std::cbrt(x[k] * x[k]), x[k]);  // d/dN (3/5)|N|^{5/3}
      else
        g[k] = wt_[c] * x[k];
    }
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index, Number* g) override {
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    Eigen::Map<Eigen::VectorXd>(g, A_.rows()) = A_ * xv;
    for (int c = 0; c < cones_; ++c) {
      const Number N = x[3 * c], t1 = x[3 * c + 1], t2 = x[3 * c + 2];
      g[A_.rows() + c] = hyperbolic_ ? mu_ * mu_ * N - (t1 * t1 + t2 * t2) / N
                                     : mu_ * mu_ * N * N - t1 * t1 - t2 * t2;
    }
    return true;
  }
  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* row, Index* col,
                  Number* v) override {
    Index k = 0;
    if (v == nullptr) {
      for (int r = 0; r < A_.outerSize(); ++r)
        for (RowMatrix::InnerIterator it(A_, r); it; ++it) {
          row[k] = r;
          col[k++] = static_cast<Index>(it.col());
        }
      for (int c = 0; c < cones_; ++c)
        for (int q = 0; q < 3; ++q) {
          row[k] = static_cast<Index>(A_.rows()) + c;
          col[k++] = 3 * c + q;
        }
      return true;
    }
    for (int r = 0; r < A_.outerSize(); ++r)
      for (RowMatrix::InnerIterator it(A_, r); it; ++it) v[k++] = it.value();
    for (int c = 0; c < cones_; ++c) {
      const Number N = x[3 * c], t1 = x[3 * c + 1], t2 = x[3 * c + 2];
      const Number d = hyperbolic_ ? 1.0 / N : 1.0;  // the squared form's row is N times this
      v[k++] = hyperbolic_ ? mu_ * mu_ + (t1 * t1 + t2 * t2) / (N * N) : 2.0 * mu_ * mu_ * N;
      v[k++] = -2.0 * t1 * d;
      v[k++] = -2.0 * t2 * d;
    }
    return true;
  }
  bool eval_h(Index n, const Number* x, bool, Number sigma, Index, const Number* lambda, bool,
              Index, Index* row, Index* col, Number* v) override {
    // The diagonal: sigma times the energy's (wn (2/3) |N|^{-1/3}, wt) and the cones'; then
    // per cone the (T1, N) and (T2, N) entries. The cone mu^2 N - |T|^2 / N has the Hessian
    //   d2/dN2 = -2 |T|^2 / N^3,  d2/dN dT_i = 2 T_i / N^2,  d2/dT_i^2 = -2 / N,
    // mu^2 N^2 - |T|^2 the Hessian diag(2 mu^2, -2, -2), times its multiplier.
    if (v == nullptr) {
      for (Index k = 0; k < n; ++k) row[k] = col[k] = k;
      for (int c = 0; c < cones_; ++c)
        for (int q = 1; q <= 2; ++q) {
          const Index k = n + 2 * c + (q - 1);
          row[k] = 3 * c + q;
          col[k] = 3 * c;
        }
      return true;
    }
    for (Index k = 0; k < n; ++k) {
      const int c = static_cast<int>(k) / per_;
      const bool normal = k % per_ == 0;
      Number h = 0.0;
      if (energy_) {
        // |N|^{-1/3} is unbounded at 0; 1e-12 <N> is far below any force that matters.
        h += sigma *
             (normal ? wn_[c] * (2.0 / 3.0) / std::cbrt(std::max(std::abs(x[k]), 1e-12)) : wt_[c]);
      }
      if (cones_ > 0) {
        const Number N = x[3 * c], t1 = x[3 * c + 1], t2 = x[3 * c + 2];
        const Number l = lambda[A_.rows() + c];
        if (hyperbolic_)
          h += l * (normal ? -2.0 * (t1 * t1 + t2 * t2) / (N * N * N) : -2.0 / N);
        else
          h += l * (normal ? 2.0 * mu_ * mu_ : -2.0);
      }
      v[k] = h;
    }
    for (int c = 0; c < cones_; ++c) {
      const Number N = x[3 * c], l = lambda[A_.rows() + c];
      v[n + 2 * c] = hyperbolic_ ? l * 2.0 * x[3 * c + 1] / (N * N) : 0.0;
      v[n + 2 * c + 1] = hyperbolic_ ? l * 2.0 * x[3 * c + 2] / (N * N) : 0.0;
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number* lambda, Number,
                         const Ipopt::IpoptData* data, Ipopt::IpoptCalculatedQuantities*) override {
    ok_ = status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT;
    x_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    lambda_ = Eigen::Map<const Eigen::VectorXd>(lambda, A_.rows());
    iterations_ = data != nullptr ? static_cast<int>(data->iter_count()) : 0;
  }

 private:
  void reset() {
    ok_ = false;  // until finalize_solution says otherwise (Ipopt may not call it)
    x_ = x0_;
    lambda_ = Eigen::VectorXd::Zero(A_.rows());
    iterations_ = 0;
  }
  const RowMatrix& A_;
  const Eigen::VectorXd& b_;
  const Eigen::VectorXd& x0_;
  int per_, contacts_ = 0, cones_ = 0;
  double mu_;
  bool energy_ = false;
  bool hyperbolic_ = false;
  int target_ = 0;
  double sign_ = 1.0;
  Eigen::VectorXd wn_, wt_, x_, lambda_;
  std::function<bool()> interrupted_;
  bool ok_ = false;
  int iterations_ = 0;
};

}  // namespace
#endif

struct AdmissibleForces::Impl {
  RowMatrix A;
  Eigen::VectorXd b, x0;
  Eigen::VectorXd trace_weight;  // per backbone contact: the sum of its N's pressure rows
  std::vector<int> column;
  int contacts = 0, per = 1;
  double mu = 0.0, mean_force = 0.0, pressure = 0.0;
  std::string who;
#ifdef GRANPACK_HAVE_IPOPT
  Ipopt::SmartPtr<AdmissibleNlp> nlp;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;

  // One Ipopt solve of the current objective, the cone in the hyperbolic or squared form,
  // the barrier parameter monotone or adaptive.
  AdmissibleSolution solve(const AdmissibleSolveOptions& o, bool hyperbolic, bool monotone) {
    if (!(o.tolerance > 0.0 && o.tolerance <= 1e-2 * (1.0 + 1e-12)))
      throw InputError(who + ": Ipopt's tolerance must be in (0, 1e-2], got " +
                       std::to_string(o.tolerance));
    if (o.max_iterations < 1 || o.max_iterations > 100000)
      throw InputError(who + ": Ipopt's iteration limit must be in [1, 1e5], got " +
                       std::to_string(o.max_iterations));
    if (Ipopt::IsNull(app)) {
      app = IpoptApplicationFactory();
      app->Options()->SetIntegerValue("print_level", 0);
      app->Options()->SetStringValue("sb", "yes");
      app->Options()->SetStringValue("mu_strategy", "adaptive");
      // Ipopt reads no options file (it would read ./ipopt.opt, so a stray file in the
      // working directory would change the results) unless GRANPACK_IPOPT_OPTIONS names
      // one, for experiments (docs/analysis.md); the options set per solve below win.
      const char* file = std::getenv("GRANPACK_IPOPT_OPTIONS");
      if (file != nullptr && *file != '\0' && !std::ifstream(file))
        throw InputError(who + ": GRANPACK_IPOPT_OPTIONS names " + file + ", which cannot be read");
      if (app->Initialize(std::string(file != nullptr ? file : "")) != Ipopt::Solve_Succeeded)
        throw InputError(who + ": Ipopt could not be initialised" +
                         (file != nullptr && *file != '\0'
                              ? std::string(" (options file ") + file + ")"
                              : std::string()));
    }
    app->Options()->SetNumericValue("tol", o.tolerance);
    app->Options()->SetIntegerValue("max_iter", o.max_iterations);
    app->Options()->SetStringValue("mu_strategy", monotone ? "monotone" : "adaptive");
    // The hyperbolic row divides by N: N >= 0 kept as it is (Ipopt relaxes bounds by 1e-8
    // and moves them when a slack underflows, by default).
    app->Options()->SetNumericValue("bound_relax_factor", hyperbolic ? 0.0 : 1e-8);
    app->Options()->SetNumericValue("slack_move", hyperbolic ? 0.0 : 1.81898940354586e-12);
    nlp->set_hyperbolic(hyperbolic);
    nlp->set_interrupt(o.interrupted);
    const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(nlp);
    AdmissibleSolution s;
    s.interrupted = st == Ipopt::User_Requested_Stop;
    s.x = nlp->x();
    s.iterations = nlp->iterations();
    s.solved = !s.interrupted && nlp->ok() &&
               (st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level);
    s.violation = violation(s.x);
    return s;
  }
#endif
  // How far x is from the set, in <N>: the equality rows, N >= 0, |T| <= mu N.
  double violation(const Eigen::VectorXd& x) const {
    double v = (A * x - b).cwiseAbs().maxCoeff();
    for (int c = 0; c < contacts; ++c) {
      const double n = x[per * c];
      v = std::max(v, -n);
      if (per == 3) v = std::max(v, std::hypot(x[3 * c + 1], x[3 * c + 2]) - mu * std::max(n, 0.0));
    }
    return v;
  }
};

AdmissibleForces::AdmissibleForces(const Packing& p, const ContactForces& f,
                                   const BackboneOptions& backbone, const std::string& who)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.who = who;
  RigidityOptions ro;
  ro.backbone = backbone;
  const EquilibriumMatrix em = equilibrium_matrix(p, f, ro, false);
  m.column = em.column;  // N's column of each backbone contact
  m.mu = p.material.friction;
  const bool frictional = m.mu > 0.0;
  m.per = frictional ? 3 : 1;
  m.contacts = em.contacts;
  if (m.contacts == 0) throw InputError(who + ": the packing has no backbone");
  for (std::size_t c = 0; c < f.size(); ++c)
    if (m.column[c] >= 0) {
      m.mean_force += f.normal_force[c];
      m.pressure += f.normal_force[c] * f.branch[c].norm();
    }
  m.mean_force /= m.contacts;
  m.pressure /= 3.0 * p.cell.volume();
  if (!(m.pressure > 0.0)) throw InputError(who + ": the state carries no pressure");

  // Linear rows: G without the last grain's three force rows, then the three diagonal
  // stress rows (the cell is diagonal: it imposes sigma_aa = P, and the shear stresses are
  // whatever the network carries), scaled so that the state's forces give 1.
  const int per_grain = frictional ? 6 : 3;
  const long keep = em.G.rows() - 3;
  std::vector<Eigen::Triplet<double> > t;
  const int last_first = per_grain * (em.grains - 1);  // the last grain's first row
  for (int k = 0; k < em.G.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(em.G, k); it; ++it) {
      long r = it.row();
      if (r >= last_first && r < last_first + 3) continue;
      if (r >= last_first + 3) r -= 3;
      t.emplace_back(static_cast<int>(r), k, it.value());
    }
  const double scale = m.mean_force / (p.cell.volume() * m.pressure);
  m.x0.resize(m.per * m.contacts);
  m.trace_weight.resize(m.contacts);
  for (std::size_t c = 0; c < f.size(); ++c) {
    if (m.column[c] < 0) continue;
    const Vec3& n = f.normal[c];
    const Vec3& r = f.branch[c];
    Vec3 t1, t2;
    tangent_basis(n, t1, t2);
    const Vec3 e[3] = {n, t1, t2};
    for (int q = 0; q < m.per; ++q)
      for (int d = 0; d < 3; ++d) {
        const double v = e[q][d] * r[d] * scale;
        if (v != 0.0) t.emplace_back(static_cast<int>(keep) + d, m.column[c] + q, v);
      }
    m.x0[m.column[c]] = f.normal_force[c] / m.mean_force;
    m.trace_weight[m.column[c] / m.per] = scale * r.norm();  // (n . r) scale, r along n
    if (frictional) {
      m.x0[m.column[c] + 1] = f.tangential[c].dot(t1) / m.mean_force;
      m.x0[m.column[c] + 2] = f.tangential[c].dot(t2) / m.mean_force;
    }
  }
  Eigen::SparseMatrix<double> full(keep + 3, m.per * m.contacts);
  full.setFromTriplets(t.begin(), t.end());
  Eigen::VectorXd full_rhs = Eigen::VectorXd::Zero(keep + 3);
  full_rhs.tail(3).setOnes();
  // Ipopt needs independent equality rows. G's dependent rows are the network's mechanisms
  // beyond the translations (a grain on two frictional contacts spinning about their line;
  // the sliding lines of a simple cubic lattice): their rows are 0 = 0, kept out.
  if (full.rows() > full.cols())
    throw InputError(who + ": the network has more equations (" + std::to_string(full.rows()) +
                     ") than force unknowns (" + std::to_string(full.cols()) +
                     "; z* below 4 with friction, 6 without): not supported");
  const std::vector<int> rows = independent_rows(full);
  const RowMatrix F = full;
  m.A.resize(static_cast<long>(rows.size()), m.per * m.contacts);
  m.b.resize(static_cast<long>(rows.size()));
  std::vector<Eigen::Triplet<double> > kept;
  for (std::size_t q = 0; q < rows.size(); ++q) {
    for (RowMatrix::InnerIterator it(F, rows[q]); it; ++it)
      kept.emplace_back(static_cast<int>(q), static_cast<int>(it.col()), it.value());
    m.b[static_cast<long>(q)] = full_rhs[rows[q]];
  }
  m.A.setFromTriplets(kept.begin(), kept.end());
#ifdef GRANPACK_HAVE_IPOPT
  m.nlp = new AdmissibleNlp(m.A, m.b, m.x0, m.per, m.mu);
#endif
}

AdmissibleForces::~AdmissibleForces() = default;

int AdmissibleForces::contacts() const { return impl_->contacts; }
int AdmissibleForces::per_contact() const { return impl_->per; }
const std::vector<int>& AdmissibleForces::column() const { return impl_->column; }
double AdmissibleForces::mean_force() const { return impl_->mean_force; }
double AdmissibleForces::pressure() const { return impl_->pressure; }
const Eigen::VectorXd& AdmissibleForces::actual() const { return impl_->x0; }

double AdmissibleForces::equality_residual(const Eigen::VectorXd& x) const {
  return (impl_->A * x - impl_->b).cwiseAbs().maxCoeff();
}

#ifndef GRANPACK_HAVE_IPOPT
namespace {
[[noreturn]] void no_ipopt(const std::string& who) {
  throw InputError(who + ": this build has no Ipopt; install coinor-libipopt-dev and rebuild");
}
}  // namespace
#endif

AdmissibleSolution AdmissibleForces::extremum(int column, double sign,
                                              const AdmissibleSolveOptions& o) {
#ifndef GRANPACK_HAVE_IPOPT
  (void)column, (void)sign, (void)o;
  no_ipopt(impl_->who);
#else
  Impl& m = *impl_;
  m.nlp->set_linear(column, sign);
  // Weak duality. For min c.x over A x = b, x in K (per contact the cone {|T| <= mu N}, or
  // {N >= 0} without friction), any y gives c.x = b.y + s.x, s = c - A^T y. Per contact
  // s_c . x_c >= (u_c - mu |v_c|) N_c (u, v: s's normal and tangential parts), so with
  // d_c = max(0, mu |v_c| - u_c), by how much s_c misses the dual cone {u >= mu |v|},
  //   c.x >= b.y - sum_c d_c N_c >= b.y - 3 max_c (d_c / w_c),
  // since every admissible network has sum_c w_c N_c = 3 (the trace of the pressure rows,
  // w_c = (n_c . r_c) scale) and N >= 0. y = -(Ipopt's equality multipliers): nearly dual
  // feasible when Ipopt converged, and a valid bound whatever it is. The same trace bounds
  // every N_t by [0, 3 / w_t]: the certificate is clamped to that range (a NaN y gives it).
  auto certificate = [&]() {
    const Eigen::VectorXd y = -m.nlp->equality_multipliers();
    Eigen::VectorXd r = -(m.A.transpose() * y);
    r[column] += sign;
    double worst = 0.0;
    for (int c = 0; c < m.contacts; ++c) {
      const double u = r[m.per * c];
      const double v = m.per == 3 ? std::hypot(r[m.per * c + 1], r[m.per * c + 2]) : 0.0;
      worst = std::max(worst, std::max(0.0, m.mu * v - u) / m.trace_weight[c]);
    }
    const double trivial = sign > 0 ? 0.0 : -3.0 / m.trace_weight[column / m.per];
    const double bound = m.b.dot(y) - 3.0 * worst;
    return std::isfinite(bound) ? std::max(bound, trivial) : trivial;
  };
  // Attempts until Ipopt's network is admissible and meets its certificate: the squared
  // cone (robust, may stop short), then the hyperbolic one with a monotone barrier, then the
  // squared one monotone, then the hyperbolic one adaptive. The best certificate of all and
  // the best admissible network are kept; `solved` says that the two meet.
  const double feasible = 1e-7, meet = 1e-5;  // in <N>
  AdmissibleSolution best;
  best.dual_bound = -std::numeric_limits<double>::infinity();
  double best_value = std::numeric_limits<double>::infinity();  // of sign x[column]
  const std::pair<bool, bool> forms[] = {
      {false, false}, {true, true}, {false, true}, {true, false}};
  for (const auto& [hyperbolic, monotone] : forms) {
    if (m.per == 1 && hyperbolic) continue;  // no cone: one linear program
    const auto t0 = std::chrono::steady_clock::now();
    AdmissibleSolution s = m.solve(o, hyperbolic, monotone);
    best.iterations += s.iterations;
    ++best.attempts;
    const double cert = certificate();
    best.dual_bound = std::max(best.dual_bound, cert);
    if (o.log) {
      char line[256];
      std::snprintf(line, sizeof line,
                    "  %s of column %d, cone %s, barrier %s: %d iterations%s, value %.9g, "
                    "certificate %.9g, violation %.2e <N>, %.1f s",
                    sign > 0 ? "min" : "max", column,
                    m.per == 1   ? "none"
                    : hyperbolic ? "hyperbolic"
                                 : "squared",
                    monotone ? "monotone" : "adaptive", s.iterations,
                    s.interrupted ? " (interrupted)"
                    : s.solved    ? ""
                                  : " (not converged)",
                    s.x[column], sign * cert, s.violation,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      o.log(line);
    }
    if (s.interrupted) {  // best.solved stays false: the loop ends at the first closed bracket
      best.interrupted = true;
      if (best.x.size() == 0) {
        best.x = s.x;
        best.violation = s.violation;
      }
      break;
    }
    const double value = sign * s.x[column];
    const bool admissible = s.violation <= feasible;
    const bool best_admissible = best.x.size() > 0 && best.violation <= feasible;
    if (best.x.size() == 0 || (admissible && (!best_admissible || value < best_value)) ||
        (!admissible && !best_admissible && s.violation < best.violation)) {
      best.x = s.x;
      best.violation = s.violation;
      best_value = value;
    }
    best.solved = best.violation <= feasible && best_value - best.dual_bound <= meet;
    if (best.solved || m.per == 1) break;
  }
  return best;
#endif
}

AdmissibleSolution AdmissibleForces::minimum_energy(const Eigen::VectorXd& wn,
                                                    const Eigen::VectorXd& wt,
                                                    const AdmissibleSolveOptions& o) {
  if (wn.size() != impl_->contacts || (impl_->per == 3 && wt.size() != impl_->contacts))
    throw InputError(impl_->who + ": one energy weight per backbone contact is needed");
#ifndef GRANPACK_HAVE_IPOPT
  (void)o;
  no_ipopt(impl_->who);
#else
  impl_->nlp->set_energy(wn, impl_->per == 3 ? wt : Eigen::VectorXd::Zero(impl_->contacts));
  // The squared cone, then, if Ipopt failed or left the set, the hyperbolic one.
  AdmissibleSolution s = impl_->solve(o, false, false);
  s.attempts = 1;
  if (impl_->per == 3 && !s.interrupted && !(s.solved && s.violation <= 1e-6)) {
    AdmissibleSolution h = impl_->solve(o, true, true);
    h.iterations += s.iterations;
    h.attempts = 2;
    if (h.interrupted || (h.solved && h.violation <= 1e-6)) return h;
  }
  return s;
#endif
}

double scaled_complementary_energy(const double* x, Eigen::Index n, int per,
                                   const Eigen::VectorXd& wn, const Eigen::VectorXd& wt) {
  // Hertz: N = k h^{3/2} stores (2/5) N h = (3/5) k^{-2/3} N^{5/3}; a linear tangential
  // spring K_T stores |T|^2 / (2 K_T) (min_energy_forces.hpp: the weights in <N> units).
  double f = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Index c = k / per;
    if (k % per == 0)
      f += wn[c] * 0.6 * std::pow(std::abs(x[k]), 5.0 / 3.0);
    else
      f += 0.5 * wt[c] * x[k] * x[k];
  }
  return f;
}

}  // namespace granpack
