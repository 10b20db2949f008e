#include "moduli/stability.hpp"

#include <algorithm>
#include <limits>
#include <memory>
#include <stdexcept>

#include "quasistatic/sparse_solver.hpp"

#ifdef GRANPACK_HAVE_SPECTRA
#include <Spectra/SymEigsShiftSolver.h>
#endif

namespace granpack {

bool have_eigen_solver() {
#ifdef GRANPACK_HAVE_SPECTRA
  return true;
#else
  return false;
#endif
}

namespace {

#ifdef GRANPACK_HAVE_SPECTRA
// y = (K - sigma I)^-1 x with one factorisation (Spectra's shift-solve operator concept).
class ShiftInvert {
 public:
  using Scalar = double;
  ShiftInvert(const Eigen::SparseMatrix<double>& K, SparseSolver& solver) : K_(K), solver_(&solver) {}
  Eigen::Index rows() const { return K_.rows(); }
  Eigen::Index cols() const { return K_.cols(); }
  void set_shift(const Scalar& sigma) {
    if (sigma != 0.0) throw std::logic_error("ShiftInvert: factorised about 0 only");
  }
  void perform_op(const Scalar* x_in, Scalar* y_out) const {
    Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(x_in, K_.rows()), y;
    if (!solver_->solve(x, y)) y.setConstant(std::numeric_limits<double>::quiet_NaN());
    Eigen::Map<Eigen::VectorXd>(y_out, K_.rows()) = y;
  }

 private:
  const Eigen::SparseMatrix<double>& K_;
  SparseSolver* solver_;
};
#endif

}  // namespace

StabilityCertificate stability_certificate(const Eigen::SparseMatrix<double>& K, int count) {
  StabilityCertificate out;
  const Eigen::SparseMatrix<double> Ks = 0.5 * (K + Eigen::SparseMatrix<double>(K.transpose()));
  auto solver = std::make_unique<SparseSolver>(LinearSolverKind::Auto);
  out.positive_definite = solver->factorize(Ks, true);
#ifdef GRANPACK_HAVE_SPECTRA
  const int n = static_cast<int>(Ks.rows());
  count = std::min(count, n - 1);
  if (count <= 0) return out;
  if (!out.positive_definite) {  // indefinite or singular: LU about 0 (fails when singular)
    solver = std::make_unique<SparseSolver>(have_suitesparse() ? LinearSolverKind::Umfpack
                                                               : LinearSolverKind::EigenLu);
    if (!solver->factorize(Ks, false)) {
      out.eigenvalues.assign(1, 0.0);  // singular: an exact zero mode
      out.converged = true;
      return out;
    }
  }
  ShiftInvert op(Ks, *solver);
  const int ncv = std::min(n, std::max(2 * count + 1, 20));
  Spectra::SymEigsShiftSolver<ShiftInvert> eigs(op, count, ncv, 0.0);
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestMagn, 1000, 1e-10);
  out.converged = eigs.info() == Spectra::CompInfo::Successful;
  if (out.converged) {
    const Eigen::VectorXd v = eigs.eigenvalues();
    out.eigenvalues.assign(v.data(), v.data() + v.size());
    std::sort(out.eigenvalues.begin(), out.eigenvalues.end());
  }
#endif
  return out;
}

}  // namespace granpack
