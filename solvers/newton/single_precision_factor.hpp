#pragma once
// A single-precision copy of a supernodal Cholesky factor L (P A P^T = L L^T, CHOLMOD's
// supernodal layout), for preconditioner solves x = A^-1 b.
//
// Why: GMRES's preconditioner (bordered_solver.hpp) is applied once per Krylov iteration,
// two triangular solves with L. They are memory-bound (L of an n = 4000 frictional
// network: 1.6e7 entries used, 130 MB read twice, 11-15 ms, ~40 % of a Newton run's time
// where contacts slide: docs/performance.md). Floats halve that traffic. The vectors and every
// sum stay in double; only L's entries are rounded (relative 6e-8), far below what a
// preconditioner that is reused across Newton iterations differs from K by. GMRES checks
// the true residual of K, so the rounding can cost iterations, never accuracy.
//
// Layout (CHOLMOD, supernodal LL^T): supernode s holds columns super[s] .. super[s+1]-1;
// its row indices are s_[pi[s] .. pi[s+1]) (the first ones are those columns), its values
// a dense column-major block at x[px[s]], leading dimension pi[s+1] - pi[s].
#include <Eigen/Core>
#include <cstdlib>
#include <memory>
#include <vector>

namespace granpack {

// The fields of a supernodal cholmod_factor this class reads (int indices: cholmod_*).
struct SupernodalFactorView {
  int n = 0;
  int nsuper = 0;
  const int* super = nullptr;  // nsuper + 1
  const int* pi = nullptr;     // nsuper + 1
  const int* px = nullptr;     // nsuper + 1
  const int* s = nullptr;      // row indices
  const double* x = nullptr;   // values
  const int* perm = nullptr;   // n: row k of L is row perm[k] of A (null: identity)
};

class SinglePrecisionFactor {
 public:
  // Copies the factor's structure and its values rounded to float. Throws std::bad_alloc
  // (and stays empty) when the copy cannot be allocated.
  void set(const SupernodalFactorView& L);
  void clear() { n_ = 0; }
  bool empty() const { return n_ == 0; }
  int size() const { return n_; }
  // x = A^-1 b = P^T L^-T L^-1 P b (sizes n). x may not alias b.
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x);

 private:
  int n_ = 0;
  std::vector<int> super_, pi_, px_, rows_, perm_;
  // L's values (px_ offsets), in a block from huge_page_malloc (huge_page_allocator.hpp:
  // its first touch would otherwise cost ~20 000 page faults at n = 4000), kept and reused
  // while large enough.
  struct FreeDeleter {
    void operator()(float* p) const { std::free(p); }
  };
  std::unique_ptr<float[], FreeDeleter> values_;
  std::size_t capacity_ = 0;
  std::vector<double> work_, gather_;  // permuted vector, one supernode's off-diagonal rows
};

}  // namespace granpack
