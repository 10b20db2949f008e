#pragma once
// Sparse direct solvers behind one switch (STYLE.md 7): CHOLMOD (symmetric positive
// definite: mu = 0 stiffness), UMFPACK (unsymmetric: friction), with Eigen's own
// SimplicialLDLT / SparseLU as fallbacks when SuiteSparse is not built in.
#include <Eigen/Sparse>
#include <memory>
#include <string>

namespace granpack {

// Auto: CHOLMOD for symmetric systems, UMFPACK for unsymmetric ones (Eigen's
// SimplicialLDLT and SparseLU without SuiteSparse). For the Newton systems of a frictional
// network, bordered_solver.hpp puts GMRES in front of these.
enum class LinearSolverKind { Auto, Cholmod, Umfpack, EigenLdlt, EigenLu };
LinearSolverKind linear_solver_from_string(const std::string& s);  // throws InputError
std::string to_string(LinearSolverKind k);
bool have_suitesparse();

class SparseSolver {
 public:
  // Auto: CHOLMOD for symmetric systems, UMFPACK otherwise (Eigen's solvers without
  // SuiteSparse). An explicit kind is used for every system; Cholmod/EigenLdlt on an
  // unsymmetric matrix is an InputError at factorize().
  explicit SparseSolver(LinearSolverKind kind);
  ~SparseSolver();
  SparseSolver(const SparseSolver&) = delete;
  SparseSolver& operator=(const SparseSolver&) = delete;

  // Factorises K (square, column-major). `symmetric`: K is symmetric (and the solver may
  // read only one triangle). Returns false when the factorisation fails: singular, or
  // not positive definite for CHOLMOD's LL^T (the matrix is then indefinite).
  bool factorize(const Eigen::SparseMatrix<double>& K, bool symmetric);
  // x = K^-1 b with the last factorisation; false when it failed, or x is not finite.
  bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x);
  // CHOLMOD: factorise in single precision on CHOLMOD's symbolic analysis, and solve with
  // that factor (single_precision_factor.hpp: for preconditioners; at n = 4000 the
  // factorisation takes 0.45 s against CHOLMOD's 0.94 s, a solve ~60 % of a double one).
  // K must then store both triangles. Falls back to CHOLMOD's double factorisation when
  // the float factor cannot be allocated. Takes effect at the next factorize(). Default off.
  void set_single_precision_solves(bool on) { single_ = on; }
  // Back-end of the last factorisation ("cholmod", "umfpack", "eigen-ldlt", "eigen-lu").
  const std::string& backend() const { return backend_; }

 private:
  struct Impl;
  bool factorize_with(LinearSolverKind k, const Eigen::SparseMatrix<double>& K);
  LinearSolverKind kind_;
  std::unique_ptr<Impl> impl_;
  std::string backend_;
  bool single_ = false;
};

}  // namespace granpack
