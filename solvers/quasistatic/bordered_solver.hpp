#pragma once
// Linear solves of Newton's systems K dq = f (network_model.hpp), K = [A B; C D]: A the
// sparse contact-graph block of the grains' unknowns, B, C the dense coupling to the
// three cell strains, D the 3 x 3 cell block. The cell rows and columns are dense, so A
// is factorised alone and the cell solved through the Schur complement S = D - C A^-1 B.
//
//   symmetric K (mu = 0, the enthalpy Hessian): CHOLMOD LL^T of A, Schur complement.
//   unsymmetric K (friction), linear solver `auto`: GMRES on the whole K, preconditioned
//     by the same bordered matrix with A replaced by the symmetric part of the caller's
//     preconditioner matrix (preconditioner_matrix.hpp; K itself by default), shifted
//     until positive definite (CHOLMOD). The asymmetry (sliding contacts, the
//     Mindlin stiffness's dependence on N) is a small part of K, so GMRES needs few
//     iterations, and a supernodal Cholesky costs a fraction of an LU of A. The factor is
//     kept and tried first on the next solve (one restart cycle), refactorised only when
//     that does not converge; GMRES's forcing term comes from the caller. When GMRES
//     stagnates above the stagnation tolerance (short of `krylov_tolerance`), the direct LU
//     (UMFPACK) solve is used instead.
//   an explicit linear solver kind: that factorisation of A, Schur complement.
#include <memory>
#include <string>

#include "quasistatic/gmres.hpp"

#include "quasistatic/network_model.hpp"
#include "quasistatic/sparse_solver.hpp"

namespace granpack {

class BorderedSolver {
 public:
  // krylov_tolerance: GMRES stops at |f - K dq| <= tol |f|. Range (0, 1).
  BorderedSolver(LinearSolverKind kind, double krylov_tolerance = 1e-10);
  ~BorderedSolver();
  BorderedSolver(const BorderedSolver&) = delete;
  BorderedSolver& operator=(const BorderedSolver&) = delete;

  // dq = (K + lambda diag(1_A, 0_cell))^-1 f. `symmetric`: K is symmetric (mu = 0).
  // Returns false when A (shifted by lambda) is singular, or not positive definite in
  // the symmetric case (CHOLMOD): the caller then raises lambda.
  // `preconditioner` (unsymmetric GMRES solves; null: K): the matrix whose symmetric part
  // (of its grain block) is factorised as preconditioner, same size as K.
  bool solve(const SparseMatrix& K, const Eigen::VectorXd& f, double lambda, bool symmetric,
             Eigen::VectorXd& dq, const SparseMatrix* preconditioner = nullptr);

  // Unsymmetric solves try the last preconditioner factor first (default true).
  void set_reuse_preconditioner(bool on) { reuse_ = on; }
  // A solve with the reused factor that takes more GMRES iterations than this leaves the
  // factor stale: the next solve factorises afresh (0, the default: never).
  void set_refresh_iterations(int n) { refresh_iterations_ = n; }
  // The preconditioner factorised and applied in single precision (default false;
  // NewtonOptions turns it on). Takes effect at the next factorisation.
  void set_single_precision_preconditioner(bool on) { preconditioner_.set_single_precision_solves(on); }
  // GMRES tolerance of the next solves (inexact Newton: the forcing term). Range (0, 1).
  void set_krylov_tolerance(double tol) { krylov_tolerance_ = tol; }
  double krylov_tolerance() const { return krylov_tolerance_; }
  // A GMRES solve that stagnates short of krylov_tolerance is accepted when its relative
  // residual is at most this (default 1e-6), else the direct LU (UMFPACK) solve is used.
  // Range (0, 1).
  void set_stagnation_tolerance(double tol) { stagnation_tolerance_ = tol; }
  long stagnated_solves() const { return stagnated_; }  // accepted short of tolerance

  long factorizations() const { return factorizations_; }  // all, since construction
  long krylov_iterations() const { return krylov_; }       // all, since construction
  double factorization_seconds() const { return factor_seconds_; }  // all, since construction
  // Unsymmetric solves done with the previous solve's preconditioner (no factorisation).
  long reused_preconditioners() const { return reused_; }
  const std::string& backend() const { return backend_; }  // of the last solve

 private:
  bool solve_direct(const SparseMatrix& K, const Eigen::VectorXd& f, double lambda,
                    bool symmetric, Eigen::VectorXd& dq);
  bool solve_krylov(const SparseMatrix& K, const SparseMatrix& Kp, const Eigen::VectorXd& f,
                    double lambda, Eigen::VectorXd& dq);
  template <class F>
  bool timed(F&& factorize);  // runs factorize(), adds its time to factor_seconds_

  LinearSolverKind kind_;
  double krylov_tolerance_;
  double stagnation_tolerance_ = 1e-6;
  long stagnated_ = 0;
  SparseSolver direct_;
  SparseSolver preconditioner_;
  SparseMatrix A_;
  // Last shift that made sym(A) SPD, / mean |diag|. Starts at 1e-8, not 0: the
  // geometric terms -N/d (I - n n) and the sliding contacts make sym(A) of a frictional
  // network indefinite by round-off-sized margins (n = 4000: CHOLMOD fails at shift 0 after
  // most of a factorisation's work, 0.45 s, and succeeds at 1e-8), and a 1e-8 shift does
  // not change the preconditioner's quality.
  double preconditioner_shift_ = 1e-8;
  struct Schur;                   // the Schur-complement data of preconditioner_'s factor
  std::unique_ptr<Schur> schur_;
  int prepared_size_ = -1;        // size of A that preconditioner_ factorised (-1: none)
  bool reuse_ = true;
  int refresh_iterations_ = 0;
  GmresWorkspace workspace_;
  long factorizations_ = 0;
  long krylov_ = 0;
  double factor_seconds_ = 0.0;
  long reused_ = 0;
  std::string backend_;
};

}  // namespace granpack
