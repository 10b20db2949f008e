#include "quasistatic/sparse_solver.hpp"

#include <algorithm>
#include <new>
#include <vector>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <cmath>

#include "model/errors.hpp"
#include "quasistatic/huge_page_allocator.hpp"
#include "quasistatic/preconditioner_matrix.hpp"
#include "quasistatic/single_precision_factor.hpp"

#ifdef GRANPACK_HAVE_SUITESPARSE
#include <Eigen/CholmodSupport>
#include <Eigen/UmfPackSupport>
#endif
#ifdef _OPENMP
#include <omp.h>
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

PreconditionerMatrix preconditioner_from_string(const std::string& s) {
  if (s == "slip-free") return PreconditionerMatrix::SlipFree;
  if (s == "sym") return PreconditionerMatrix::Stiffness;
  if (s == "completed") return PreconditionerMatrix::Completed;
  throw InputError("preconditioner = '" + s + "': must be one of slip-free, sym, completed");
}

std::string to_string(PreconditionerMatrix m) {
  switch (m) {
    case PreconditionerMatrix::SlipFree: return "slip-free";
    case PreconditionerMatrix::Stiffness: return "sym";
    case PreconditionerMatrix::Completed: return "completed";
  }
  return "?";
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

#ifdef GRANPACK_HAVE_SUITESPARSE
// Eigen's wrapper with its cholmod_factor in reach (a protected member).
struct CholmodLLT : Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower> {
  // The supernodal structure of the last analysis (numeric values or not).
  SupernodalFactorView symbolic_view() const {
    const cholmod_factor* L = m_cholmodFactor;
    SupernodalFactorView v;
    if (!L || !L->is_super || L->itype != CHOLMOD_INT || !L->px) return v;
    v.n = static_cast<int>(L->n);
    v.nsuper = static_cast<int>(L->nsuper);
    v.super = static_cast<const int*>(L->super);
    v.pi = static_cast<const int*>(L->pi);
    v.px = static_cast<const int*>(L->px);
    v.s = static_cast<const int*>(L->s);
    v.perm = static_cast<const int*>(L->Perm);
    return v;
  }
};
#endif

// CHOLMOD 3's supernodal factorisation runs its zeroing and assembly loops in
// CHOLMOD_OMP_NUM_THREADS OpenMP threads, a constant of the library's build (4 in Debian's),
// whatever the machine has. On 2 cores the oversubscribed threads cost ~15 % of an
// n = 4000 factorisation (docs/performance.md, "CHOLMOD's OpenMP threads"). With OpenMP's
// dynamic adjustment on, libgomp gives a team at most the number of CPUs minus the
// rounded load average (at least 1); it is turned on for the factorisations only (the DEM
// pair loop's team must keep its size: dem_options.hpp) and restored after. The results
// do not depend on it: those loops write disjoint entries.
class DynamicOpenMpThreads {
 public:
#ifdef _OPENMP
  DynamicOpenMpThreads() : was_(omp_get_dynamic()) { omp_set_dynamic(1); }
  ~DynamicOpenMpThreads() { omp_set_dynamic(was_); }

 private:
  int was_;
#else
  DynamicOpenMpThreads() {}  // nothing to adjust without OpenMP
#endif
};

struct SparseSolver::Impl {
  LinearSolverKind active = LinearSolverKind::Auto;
  bool ready = false;  // the last factorisation succeeded
  SinglePrecisionFactor single;  // empty unless single-precision solves are on
#ifdef GRANPACK_HAVE_SUITESPARSE
  CholmodLLT cholmod;
  Eigen::UmfPackLU<SpMat> umfpack;
#endif
  Eigen::SimplicialLDLT<SpMat, Eigen::Lower> ldlt;
  Eigen::SparseLU<SpMat, Eigen::COLAMDOrdering<int>> lu;
  // Sparsity pattern of the last symbolic analysis (CHOLMOD, UMFPACK): successive Newton
  // matrices of an unchanged contact set share it, and the fill-reducing ordering is a
  // large part of a factorisation's cost at n = 4000.
  LinearSolverKind analyzed = LinearSolverKind::Auto;
  std::vector<int> outer, inner;

  // True when K has the pattern analysed last for `kind`; otherwise records it.
  bool same_pattern(const SpMat& K, LinearSolverKind kind) {
    if (!K.isCompressed()) {
      analyzed = LinearSolverKind::Auto;
      return false;
    }
    const int cols = static_cast<int>(K.cols());
    const int nnz = static_cast<int>(K.nonZeros());
    const bool same = analyzed == kind && static_cast<int>(outer.size()) == cols + 1 &&
                      static_cast<int>(inner.size()) == nnz &&
                      std::equal(outer.begin(), outer.end(), K.outerIndexPtr()) &&
                      std::equal(inner.begin(), inner.end(), K.innerIndexPtr());
    if (!same) {
      analyzed = kind;
      outer.assign(K.outerIndexPtr(), K.outerIndexPtr() + cols + 1);
      inner.assign(K.innerIndexPtr(), K.innerIndexPtr() + nnz);
    }
    return same;
  }
};

SparseSolver::SparseSolver(LinearSolverKind kind) : kind_(kind), impl_(new Impl) {
#ifdef GRANPACK_HAVE_SUITESPARSE
  use_huge_pages_for_sparse_factors();  // the factors' first touch: huge_page_allocator.hpp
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
  impl_->ready = false;  // until factorize_with returns true (it may throw)
  impl_->ready = factorize_with(k, K);
  return impl_->ready;
}

bool SparseSolver::factorize_with(LinearSolverKind k, const SpMat& K) {
  switch (k) {
#ifdef GRANPACK_HAVE_SUITESPARSE
    case LinearSolverKind::Cholmod: {
      const DynamicOpenMpThreads dynamic;
      impl_->single.clear();
      if (!impl_->same_pattern(K, k)) impl_->cholmod.analyzePattern(K);
      if (single_ && K.isCompressed()) {
        // Factorised in floats on CHOLMOD's analysis (single_precision_factor.hpp).
        const SupernodalFactorView v = impl_->cholmod.symbolic_view();
        if (v.n > 0 && v.n == K.rows()) {
          const SymmetricMatrixView a{static_cast<int>(K.rows()), K.outerIndexPtr(),
                                      K.innerIndexPtr(), K.valuePtr()};
          try {
            return impl_->single.factorize(v, a);
          } catch (const std::bad_alloc&) {
            impl_->single.clear();  // no memory for it: CHOLMOD's double factorisation
          }
        }
      }
      impl_->cholmod.factorize(K);
      return impl_->cholmod.info() == Eigen::Success;
    }
    case LinearSolverKind::Umfpack:
      if (!impl_->same_pattern(K, k)) impl_->umfpack.analyzePattern(K);
      impl_->umfpack.factorize(K);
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

bool SparseSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  if (!impl_->ready) return false;
  switch (impl_->active) {
#ifdef GRANPACK_HAVE_SUITESPARSE
    case LinearSolverKind::Cholmod:
      if (!impl_->single.empty()) {
        if (b.size() != impl_->single.size()) return false;
        impl_->single.solve(b, x);
      } else {
        x = impl_->cholmod.solve(b);
      }
      break;
    case LinearSolverKind::Umfpack: x = impl_->umfpack.solve(b); break;
#endif
    case LinearSolverKind::EigenLdlt: x = impl_->ldlt.solve(b); break;
    default: x = impl_->lu.solve(b); break;
  }
  return x.size() == b.size() && x.allFinite();
}

}  // namespace granpack
