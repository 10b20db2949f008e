#include "network/force_bounds.hpp"

#include <Eigen/Sparse>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "model/errors.hpp"
#include "network/rigidity.hpp"

#ifdef GRANPACK_HAVE_IPOPT
#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#endif

namespace granpack {

void ForceBoundsOptions::validate() const {
  backbone.validate();
  require_range("force_bounds.tolerance", tolerance, 0.0, 1e-2 * (1.0 + 1e-12), false);
  require_range("force_bounds.max_iterations", max_iterations, 1.0, 1e5 + 1e-9, true);
}

#ifdef GRANPACK_HAVE_IPOPT
namespace {

using Ipopt::Index;
using Ipopt::Number;

// The admissible set in x = f / <N> (per contact N, T1, T2 along n, t1, t2 of
// rigidity.hpp's tangent_basis; N only when mu = 0):
//   linear rows  A x = b: the grain balances (G, without the last grain's three force
//                rows, which follow from the others: the translations) and the three
//                diagonal components of (<N> / (Omega P)) sum_c f_c r_c = 1;
//   cone rows    mu^2 N^2 - T1^2 - T2^2 >= 0 (mu > 0), with N >= 0 the cone (no gradient
//                at N = T = 0: the bounds are approximate there, force_bounds.hpp); its
//                concave form mu N + eps - sqrt(|T|^2 + eps^2) >= 0 was tried and converged
//                worse (D, n = 1000: 381 s and no convergence, against 30 s);
//                bounds N >= 0.
// Objective: +-x of one contact's N.
class AdmissibleForces : public Ipopt::TNLP {
 public:
  AdmissibleForces(Eigen::SparseMatrix<double, Eigen::RowMajor> A, Eigen::VectorXd b,
                   Eigen::VectorXd start, int per_contact, double mu)
      : A_(std::move(A)), b_(std::move(b)), x0_(std::move(start)), per_(per_contact), mu_(mu) {
    contacts_ = static_cast<int>(x0_.size()) / per_;
    cones_ = per_ == 3 ? contacts_ : 0;
  }
  void set_target(int column, double sign) {
    target_ = column;
    sign_ = sign;
    ok_ = false;  // until finalize_solution says otherwise (Ipopt may not call it)
    value_ = 0.0;
  }
  double value() const { return value_; }
  bool ok() const { return ok_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = static_cast<Index>(x0_.size());
    m = static_cast<Index>(A_.rows()) + cones_;
    nnz_jac = static_cast<Index>(A_.nonZeros()) + 3 * cones_;
    nnz_h = 3 * cones_;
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
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = sign_ * x[target_];
    return true;
  }
  bool eval_grad_f(Index n, const Number*, bool, Number* g) override {
    for (Index k = 0; k < n; ++k) g[k] = 0.0;
    g[target_] = sign_;
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index, Number* g) override {
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    Eigen::Map<Eigen::VectorXd>(g, A_.rows()) = A_ * xv;
    for (int c = 0; c < cones_; ++c) {
      const Number N = x[3 * c], t1 = x[3 * c + 1], t2 = x[3 * c + 2];
      g[A_.rows() + c] = mu_ * mu_ * N * N - t1 * t1 - t2 * t2;
    }
    return true;
  }
  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* row, Index* col,
                  Number* v) override {
    Index k = 0;
    if (v == nullptr) {
      for (int r = 0; r < A_.outerSize(); ++r)
        for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(A_, r); it; ++it) {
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
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(A_, r); it; ++it)
        v[k++] = it.value();
    for (int c = 0; c < cones_; ++c) {
      v[k++] = 2.0 * mu_ * mu_ * x[3 * c];
      v[k++] = -2.0 * x[3 * c + 1];
      v[k++] = -2.0 * x[3 * c + 2];
    }
    return true;
  }
  bool eval_h(Index, const Number*, bool, Number, Index, const Number* lambda, bool, Index,
              Index* row, Index* col, Number* v) override {
    // Only the cone rows are curved: diag(2 mu^2, -2, -2) per contact (the lower triangle).
    for (int c = 0; c < cones_; ++c)
      for (int q = 0; q < 3; ++q) {
        const Index k = 3 * c + q;
        if (v == nullptr) {
          row[k] = col[k] = k;
        } else {
          const Number l = lambda[A_.rows() + c];
          v[k] = (q == 0 ? 2.0 * mu_ * mu_ : -2.0) * l;
        }
      }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    ok_ = status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT;
    value_ = x[target_];
  }

 private:
  Eigen::SparseMatrix<double, Eigen::RowMajor> A_;
  Eigen::VectorXd b_, x0_;
  int per_, contacts_ = 0, cones_ = 0;
  double mu_;
  int target_ = 0;
  double sign_ = 1.0;
  double value_ = 0.0;
  bool ok_ = false;
};

}  // namespace
#endif

ForceBounds contact_force_bounds(const Packing& p, const ContactForces& f,
                                 const std::vector<int>& contacts, const ForceBoundsOptions& o) {
  o.validate();
#ifndef GRANPACK_HAVE_IPOPT
  (void)p;
  (void)f;
  (void)contacts;
  throw InputError(
      "force bounds: this build has no Ipopt; install coinor-libipopt-dev and rebuild");
#else
  const auto t0 = std::chrono::steady_clock::now();
  RigidityOptions ro;
  ro.backbone = o.backbone;
  const EquilibriumMatrix em = equilibrium_matrix(p, f, ro, false);
  const std::vector<int>& column = em.column;  // N's column of each backbone contact
  const bool frictional = p.material.friction > 0.0;
  const int per = frictional ? 3 : 1;
  const int nc = em.contacts;
  ForceBounds out;
  if (nc == 0) throw InputError("force bounds: the packing has no backbone");
  for (std::size_t c = 0; c < f.size(); ++c)
    if (column[c] >= 0) out.mean_force += f.normal_force[c];
  for (int c : contacts)
    if (c < 0 || c >= static_cast<int>(f.size()) || column[c] < 0)
      throw InputError("force bounds: contact " + std::to_string(c) +
                       " is not a backbone contact of this state");
  out.mean_force /= nc;
  // P of the backbone's own forces: (1 / (3 Omega)) sum_c N_c |r_c| (the trace of eq. 5;
  // tangential forces add nothing to it), so that the state's forces are admissible.
  for (std::size_t c = 0; c < f.size(); ++c)
    if (column[c] >= 0) out.pressure += f.normal_force[c] * f.branch[c].norm();
  out.pressure /= 3.0 * p.cell.volume();
  if (!(out.pressure > 0.0)) throw InputError("force bounds: the state carries no pressure");

  // Linear rows: G without the last grain's three force rows, then the three diagonal
  // stress rows (the cell is diagonal: it imposes sigma_aa = P, and the shear stresses are
  // whatever the network carries).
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
  const double scale = out.mean_force / (p.cell.volume() * out.pressure);
  Eigen::VectorXd x0(per * nc);
  for (std::size_t c = 0; c < f.size(); ++c) {
    if (column[c] < 0) continue;
    const Vec3& n = f.normal[c];
    const Vec3& r = f.branch[c];
    Vec3 t1, t2;
    tangent_basis(n, t1, t2);
    const Vec3 e[3] = {n, t1, t2};
    for (int q = 0; q < per; ++q) {
      for (int d = 0; d < 3; ++d) {
        const double v = e[q][d] * r[d] * scale;
        if (v != 0.0) t.emplace_back(static_cast<int>(keep) + d, column[c] + q, v);
      }
    }
    x0[column[c]] = f.normal_force[c] / out.mean_force;
    if (frictional) {
      x0[column[c] + 1] = f.tangential[c].dot(t1) / out.mean_force;
      x0[column[c] + 2] = f.tangential[c].dot(t2) / out.mean_force;
    }
  }
  Eigen::SparseMatrix<double> full(keep + 3, per * nc);
  full.setFromTriplets(t.begin(), t.end());
  Eigen::VectorXd full_rhs = Eigen::VectorXd::Zero(keep + 3);
  full_rhs.tail(3).setOnes();
  // Ipopt needs independent equality rows. G's dependent rows are the network's mechanisms
  // beyond the translations (a grain on two frictional contacts spinning about their line;
  // the sliding lines of a simple cubic lattice): their rows are 0 = 0, kept out.
  if (full.rows() > full.cols())
    throw InputError("force bounds: the network has more equations (" +
                     std::to_string(full.rows()) + ") than force unknowns (" +
                     std::to_string(full.cols()) +
                     "; z* below 4 with friction, 6 without): "
                     "not supported");
  const std::vector<int> rows = independent_rows(full);
  Eigen::SparseMatrix<double, Eigen::RowMajor> F = full;
  Eigen::SparseMatrix<double, Eigen::RowMajor> A(static_cast<long>(rows.size()), per * nc);
  Eigen::VectorXd rhs(static_cast<long>(rows.size()));
  {
    std::vector<Eigen::Triplet<double> > kept;
    for (std::size_t q = 0; q < rows.size(); ++q) {
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(F, rows[q]); it; ++it)
        kept.emplace_back(static_cast<int>(q), static_cast<int>(it.col()), it.value());
      rhs[static_cast<long>(q)] = full_rhs[rows[q]];
    }
    A.setFromTriplets(kept.begin(), kept.end());
  }

  Ipopt::SmartPtr<AdmissibleForces> nlp =
      new AdmissibleForces(A, rhs, x0, per, p.material.friction);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetNumericValue("tol", o.tolerance);
  app->Options()->SetIntegerValue("max_iter", o.max_iterations);
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  if (app->Initialize() != Ipopt::Solve_Succeeded)
    throw InputError("force bounds: Ipopt could not be initialised");
  for (int c : contacts) {
    ContactForceBound cb;
    cb.contact = c;
    cb.actual = f.normal_force[c];
    bool solved = true;
    for (double sign : {1.0, -1.0}) {
      nlp->set_target(column[c], sign);
      const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(nlp);
      solved = solved && nlp->ok() &&
               (st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level);
      (sign > 0 ? cb.lower : cb.upper) = nlp->value() * out.mean_force;
    }
    cb.solved = solved;
    out.bounds.push_back(cb);
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
#endif
}

}  // namespace granpack
