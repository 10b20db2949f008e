#include "newton/sparse_solver.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <cmath>

#include "model/errors.hpp"

#ifdef GRANPACK_HAVE_SUITESPARSE
#include <Eigen/CholmodSupport>
#include <Eigen/UmfPackSupport>
#endif

namespace granpack {

LinearSolverKind linear_solver_from_string(const std::string& s) {
  if (s == "auto") return LinearSolverKind::Auto;
  if (s == "cholmod") return LinearSolverKind::Cholmod;
  if (s == "umfpack") return LinearSolverKind::Umfpack;
  if (s == "eigen-ldlt") return LinearSolverKind::EigenLdlt;
  if (s == "eigen-lu") return LinearSolverKind::EigenLu;
  throw InputError("linear_solver = '" + s +
                   "': must be one of auto, cholmod, umfpack, eigen-ldlt, eigen-lu");
}

std::string to_string(LinearSolverKind k) {
  switch (k) {
    case LinearSolverKind::Auto: return "auto";
    case LinearSolverKind::Cholmod: return "cholmod";
    case LinearSolverKind::Umfpack: return "umfpack";
    case LinearSolverKind::EigenLdlt: return "eigen-ldlt";
    case LinearSolverKind::EigenLu: return "eigen-lu";
  }
  return "?";
}

bool have_suitesparse() {
#ifdef GRANPACK_HAVE_SUITESPARSE
  return true;
#else
  return false;
#endif
}

using SpMat = Eigen::SparseMatrix<double>;

struct SparseSolver::Impl {
  LinearSolverKind active = LinearSolverKind::Auto;
  bool preconditioned = false;  // Auto, unsymmetric: GMRES with the symmetric part's factor
  bool lu_ready = false;        // UMFPACK factor of K computed (fallback)
  SpMat K;                      // the unsymmetric matrix (preconditioned mode)
#ifdef GRANPACK_HAVE_SUITESPARSE
  Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower> cholmod;
  Eigen::UmfPackLU<SpMat> umfpack;
#endif
  Eigen::SimplicialLDLT<SpMat, Eigen::Lower> ldlt;
  Eigen::SparseLU<SpMat, Eigen::COLAMDOrdering<int>> lu;
};

SparseSolver::SparseSolver(LinearSolverKind kind) : kind_(kind), impl_(new Impl) {
#ifdef GRANPACK_HAVE_SUITESPARSE
  impl_->cholmod.cholmod().print = 0;  // "not positive definite" is a status here, not news
#endif
  if (!have_suitesparse() &&
      (kind == LinearSolverKind::Cholmod || kind == LinearSolverKind::Umfpack))
    throw InputError("linear_solver = '" + to_string(kind) +
                     "': not available (built without SuiteSparse); use auto, eigen-ldlt "
                     "or eigen-lu");
}

SparseSolver::~SparseSolver() = default;

bool SparseSolver::factorize(const SpMat& K, bool symmetric) {
  LinearSolverKind k = kind_;
  impl_->preconditioned = false;
  krylov_ = 0;
#ifdef GRANPACK_HAVE_SUITESPARSE
  if (k == LinearSolverKind::Auto && !symmetric) {
    const SpMat S = 0.5 * (K + SpMat(K.transpose()));
    impl_->cholmod.compute(S);
    if (impl_->cholmod.info() == Eigen::Success) {
      impl_->K = K;
      impl_->preconditioned = true;
      impl_->lu_ready = false;
      impl_->active = LinearSolverKind::Cholmod;
      backend_ = "gmres+cholmod";
      return true;
    }
  }
#endif
  if (k == LinearSolverKind::Auto) {
    if (have_suitesparse())
      k = symmetric ? LinearSolverKind::Cholmod : LinearSolverKind::Umfpack;
    else
      k = symmetric ? LinearSolverKind::EigenLdlt : LinearSolverKind::EigenLu;
  }
  if (!symmetric && (k == LinearSolverKind::Cholmod || k == LinearSolverKind::EigenLdlt))
    throw InputError("linear_solver = '" + to_string(k) +
                     "': needs a symmetric matrix (mu = 0); use umfpack or eigen-lu");
  impl_->active = k;
  backend_ = to_string(k);
  switch (k) {
#ifdef GRANPACK_HAVE_SUITESPARSE
    case LinearSolverKind::Cholmod:
      impl_->cholmod.compute(K);
      return impl_->cholmod.info() == Eigen::Success;
    case LinearSolverKind::Umfpack:
      impl_->umfpack.compute(K);
      return impl_->umfpack.info() == Eigen::Success;
#endif
    case LinearSolverKind::EigenLdlt: {
      impl_->ldlt.compute(K);
      if (impl_->ldlt.info() != Eigen::Success) return false;
      // LDL^T without pivoting: a zero or non-finite pivot means a singular matrix.
      const auto& dv = impl_->ldlt.vectorD();
      for (int q = 0; q < dv.size(); ++q)
        if (!(std::abs(dv[q]) > 0.0) || !std::isfinite(dv[q])) return false;
      return true;
    }
    default:
      impl_->lu.compute(K);
      return impl_->lu.info() == Eigen::Success;
  }
}

namespace {

// Right-preconditioned restarted GMRES(m) for K x = b with M^-1 = prec: stops at
// |b - K x| <= tol |b|. Returns false when it stalls (restarts without progress).
template <class Prec>
bool gmres(const SpMat& K, const Eigen::VectorXd& b, Prec prec, double tol, int restart,
           int max_iter, Eigen::VectorXd& x, int& iterations) {
  const int n = static_cast<int>(b.size());
  x.setZero(n);
  const double bnorm = b.norm();
  iterations = 0;
  if (bnorm == 0.0) return true;
  Eigen::MatrixXd V(n, restart + 1), Z(n, restart), H = Eigen::MatrixXd::Zero(restart + 1, restart);
  Eigen::VectorXd r = b, cs(restart), sn(restart), g(restart + 1), w;
  double last = bnorm;
  while (iterations < max_iter) {
    r = b - K * x;
    double beta = r.norm();
    if (beta <= tol * bnorm) return true;
    V.col(0) = r / beta;
    g.setZero();
    g[0] = beta;
    H.setZero();
    int j = 0;
    for (; j < restart && iterations < max_iter; ++j, ++iterations) {
      Z.col(j) = prec(V.col(j));
      w = K * Z.col(j);
      for (int i = 0; i <= j; ++i) {
        H(i, j) = w.dot(V.col(i));
        w -= H(i, j) * V.col(i);
      }
      H(j + 1, j) = w.norm();
      if (H(j + 1, j) > 0.0) V.col(j + 1) = w / H(j + 1, j);
      for (int i = 0; i < j; ++i) {  // apply the previous Givens rotations
        const double t = cs[i] * H(i, j) + sn[i] * H(i + 1, j);
        H(i + 1, j) = -sn[i] * H(i, j) + cs[i] * H(i + 1, j);
        H(i, j) = t;
      }
      const double den = std::hypot(H(j, j), H(j + 1, j));
      cs[j] = H(j, j) / den;
      sn[j] = H(j + 1, j) / den;
      H(j, j) = den;
      H(j + 1, j) = 0.0;
      g[j + 1] = -sn[j] * g[j];
      g[j] = cs[j] * g[j];
      if (std::abs(g[j + 1]) <= tol * bnorm || H(j + 1, j) == 0.0) {  // converged / breakdown
        ++j;
        ++iterations;
        break;
      }
    }
    const Eigen::VectorXd y =
        H.topLeftCorner(j, j).triangularView<Eigen::Upper>().solve(g.head(j));
    x += Z.leftCols(j) * y;
    const double now = (b - K * x).norm();
    if (now <= tol * bnorm) return true;
    if (!(now < 0.5 * last)) return false;  // a restart without real progress
    last = now;
  }
  return false;
}

}  // namespace

bool SparseSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
#ifdef GRANPACK_HAVE_SUITESPARSE
  if (impl_->preconditioned) {
    auto prec = [this](const Eigen::VectorXd& v) -> Eigen::VectorXd {
      return impl_->cholmod.solve(v);
    };
    if (!impl_->lu_ready &&
        gmres(impl_->K, b, prec, 1e-13, 40, 200, x, krylov_) && x.allFinite())
      return true;
    if (!impl_->lu_ready) {  // GMRES stalled: LU of K, kept for the other solves
      impl_->umfpack.compute(impl_->K);
      if (impl_->umfpack.info() != Eigen::Success) return false;
      impl_->lu_ready = true;
      backend_ = "umfpack";
    }
    x = impl_->umfpack.solve(b);
    return x.size() == b.size() && x.allFinite();
  }
#endif
  switch (impl_->active) {
#ifdef GRANPACK_HAVE_SUITESPARSE
    case LinearSolverKind::Cholmod: x = impl_->cholmod.solve(b); break;
    case LinearSolverKind::Umfpack: x = impl_->umfpack.solve(b); break;
#endif
    case LinearSolverKind::EigenLdlt: x = impl_->ldlt.solve(b); break;
    default: x = impl_->lu.solve(b); break;
  }
  return x.size() == b.size() && x.allFinite();
}

}  // namespace granpack
