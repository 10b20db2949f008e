#include "quasistatic/bordered_solver.hpp"

#include <chrono>

#include "model/errors.hpp"
#include "quasistatic/gmres.hpp"

namespace granpack {

namespace {

// The blocks of K = [A B; C D] (D: the last three rows and columns).
struct Border {
  Eigen::MatrixXd B, C;
  Eigen::Matrix3d D;
  Border() = default;
  explicit Border(const SparseMatrix& K) { set(K); }
  void set(const SparseMatrix& K) {
    const int m = static_cast<int>(K.rows()) - 3;
    B = Eigen::MatrixXd(K.block(0, m, m, 3));
    C = Eigen::MatrixXd(K.block(m, 0, 3, m));
    D = Eigen::MatrixXd(K.block(m, m, 3, 3));
  }
};

// Schur-complement solve of [A B; C D] x = b with `solver` holding a factor of A:
// X = A^-1 B (precomputed), S = D - C X; x_cell = S^-1 (b_cell - C A^-1 b_A),
// x_A = A^-1 b_A - X x_cell.
struct SchurSolve {
  Eigen::MatrixXd X;
  Eigen::FullPivLU<Eigen::Matrix3d> S;
  bool prepare(SparseSolver& solver, const Border& k) {
    X.resize(k.B.rows(), 3);
    Eigen::VectorXd col;
    for (int q = 0; q < 3; ++q) {
      if (!solver.solve(k.B.col(q), col)) return false;
      X.col(q) = col;
    }
    S.compute(k.D - k.C * X);
    return S.isInvertible();
  }
  bool apply(SparseSolver& solver, const Border& k, const Eigen::VectorXd& b,
             Eigen::VectorXd& x) const {
    const int m = static_cast<int>(X.rows());
    Eigen::VectorXd z;
    if (!solver.solve(b.head(m), z)) return false;
    const Eigen::Vector3d de = S.solve(Eigen::Vector3d(b.tail<3>() - k.C * z));
    x.resize(m + 3);
    x.head(m) = z - X * de;
    x.tail<3>() = de;
    return x.allFinite();
  }
};

}  // namespace

template <class F>
bool BorderedSolver::timed(F&& factorize) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool ok = factorize();
  factor_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return ok;
}

// The preconditioner of the unsymmetric solves: the bordered matrix at factorisation
// time (its cell blocks with it), kept as it is while the factor is reused: a
// preconditioner need only be close to K, and recomputing A^-1 B for the current cell
// blocks would cost three triangular solves per Newton iteration.
struct BorderedSolver::Schur : SchurSolve {
  Border border;
};

BorderedSolver::BorderedSolver(LinearSolverKind kind, double krylov_tolerance)
    : kind_(kind),
      krylov_tolerance_(krylov_tolerance),
      direct_(kind),
      preconditioner_(LinearSolverKind::Auto),
      schur_(new Schur) {
  require_range("krylov_tolerance", krylov_tolerance, 0.0, 1.0, false);
}

BorderedSolver::~BorderedSolver() = default;

bool BorderedSolver::solve(const SparseMatrix& K, const Eigen::VectorXd& f, double lambda,
                           bool symmetric, Eigen::VectorXd& dq,
                           const SparseMatrix* preconditioner) {
  if (!symmetric && kind_ == LinearSolverKind::Auto && have_suitesparse() &&
      solve_krylov(K, preconditioner ? *preconditioner : K, f, lambda, dq))
    return true;
  return solve_direct(K, f, lambda, symmetric, dq);
}

bool BorderedSolver::solve_direct(const SparseMatrix& K, const Eigen::VectorXd& f,
                                  double lambda, bool symmetric, Eigen::VectorXd& dq) {
  const int m = static_cast<int>(K.rows()) - 3;
  A_ = K.topLeftCorner(m, m);
  if (lambda != 0.0)
    for (int q = 0; q < m; ++q) A_.coeffRef(q, q) += lambda;
  ++factorizations_;
  const bool ok = timed([&] { return direct_.factorize(A_, symmetric); });
  backend_ = direct_.backend();
  if (!ok) return false;
  const Border k(K);
  SchurSolve schur;
  return schur.prepare(direct_, k) && schur.apply(direct_, k, f, dq);
}

bool BorderedSolver::solve_krylov(const SparseMatrix& K, const SparseMatrix& Kp,
                                  const Eigen::VectorXd& f, double lambda, Eigen::VectorXd& dq) {
  const int m = static_cast<int>(K.rows()) - 3;
  auto apply = [&](const Eigen::VectorXd& v, Eigen::VectorXd& out) {
    out.noalias() = K * v;
    if (lambda != 0.0) out.head(m) += lambda * v.head(m);
  };
  auto prec = [&](const Eigen::VectorXd& v, Eigen::VectorXd& out) {
    if (!schur_->apply(preconditioner_, schur_->border, v, out)) out.setZero(v.size());
  };
  // Inexact Newton: a GMRES that stagnated short of its tolerance still gives a good step
  // when it meets stagnation_tolerance_ (set_stagnation_tolerance); the line search guards
  // it. Newton's inexact mode uses the loosest forcing term, 1e-3 (a descent direction of
  // |f|^2, the residual divided by ~1000): it was 1e-6, and on A, n = 4000, 3.16 -> 1 MPa
  // on unloading, the last iteration from 5.3e-10 P a^2 stagnated at 1e-5 with a fresh
  // factor and fell back to UMFPACK, 14.8 s.
  auto good = [&](const GmresResult& r) {
    const bool ok = (r.converged || r.relative_residual <= stagnation_tolerance_) && dq.allFinite();
    if (ok && !r.converged) ++stagnated_;
    return ok;
  };
  // The factor of the last solve first (successive Newton matrices are alike; a
  // factorisation costs ~50 GMRES iterations at n = 4000): one restart cycle with it and
  // the cell blocks of its factorisation; a fresh factorisation if that does not converge
  // (GMRES tests the true residual of K, so a stale preconditioner costs iterations, never
  // accuracy).
  if (reuse_ && prepared_size_ == m) {
    const GmresResult r = gmres(apply, prec, f, krylov_tolerance_, 60, 60, dq, workspace_);
    krylov_ += r.iterations;
    if (r.converged && dq.allFinite()) {
      ++reused_;
      backend_ = "gmres+cholmod";
      // Converged, but at a cost that a fresh factor would cut: refactorise next time.
      if (refresh_iterations_ > 0 && r.iterations > refresh_iterations_) prepared_size_ = -1;
      return true;
    }
  }
  prepared_size_ = -1;
  A_ = Kp.topLeftCorner(m, m);
  SparseMatrix S = 0.5 * (A_ + SparseMatrix(A_.transpose()));
  const double dmean = S.diagonal().cwiseAbs().mean();
  // Shift the symmetric part until CHOLMOD accepts it: sliding contacts and the geometric
  // terms can make it indefinite; any SPD approximation of A serves as preconditioner.
  // Starts from the relative shift that worked last time (successive Newton matrices
  // are alike), then multiplies it by 100.
  double rel = preconditioner_shift_;
  double shift = lambda + rel * dmean;
  for (int q = 0; q < m; ++q) S.coeffRef(q, q) += shift;
  bool factored = false;
  for (int attempt = 0; attempt < 8 && !factored; ++attempt) {
    ++factorizations_;
    factored = timed([&] { return preconditioner_.factorize(S, true); });
    if (factored) break;
    rel = rel == 0.0 ? 1e-8 : 100.0 * rel;
    const double next = lambda + rel * dmean;
    for (int q = 0; q < m; ++q) S.coeffRef(q, q) += next - shift;
    shift = next;
  }
  if (!factored) return false;
  preconditioner_shift_ = rel;
  schur_->border.set(K);
  if (!schur_->prepare(preconditioner_, schur_->border)) return false;
  prepared_size_ = m;
  const GmresResult r = gmres(apply, prec, f, krylov_tolerance_, 60, 600, dq, workspace_);
  krylov_ += r.iterations;
  backend_ = "gmres+cholmod";
  return good(r);
}

}  // namespace granpack
