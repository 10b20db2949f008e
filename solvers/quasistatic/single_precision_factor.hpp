#pragma once
// A supernodal Cholesky factor L in single precision (P A P^T = L L^T, CHOLMOD's
// supernodal layout), factorised here on CHOLMOD's symbolic analysis, for the
// preconditioner solves x = A^-1 b of GMRES (bordered_solver.hpp).
//
// Why floats:
// - The solves: two triangular solves with L per Krylov iteration, memory-bound (L of an
//   n = 4000 frictional network: 1.6e7 entries, 130 MB in doubles read twice, 11-15 ms,
//   ~40 % of a Newton run where contacts slide). Floats halve that traffic; the vectors and
//   every sum stay in double (docs/performance.md, "single-precision preconditioner").
// - The factorisation: CHOLMOD 3 factorises in double only. One factorisation of that
//   network (2.6e10 flops, two thirds of them in dgemm) took 0.9-1.0 s, a third of auto's
//   time for a sqrt(10) step. In floats (left-looking supernodal LL^T as CHOLMOD's, with
//   ssyrk, sgemm, strsm, spotrf) the vector width doubles and the traffic halves: 0.45 s
//   (docs/performance.md, "float factorisation").
// Accuracy: a backward-stable factorisation in floats is the exact factor of A + E with
// |E| ~ eps_float |L| |L|^T, the same size of perturbation as rounding a double factor to
// floats (what 6f13028 did, with the same GMRES iteration counts), far below what a
// preconditioner reused across Newton iterations differs from K by. GMRES checks the true
// residual of K, so the rounding can cost iterations, never accuracy. A matrix within that
// distance of singular has no float factor: factorize() then fails and the caller's shift
// grows (bordered_solver.hpp).
//
// Layout (CHOLMOD, supernodal LL^T): supernode s holds columns super[s] .. super[s+1]-1;
// its row indices are s_[pi[s] .. pi[s+1]) (the first ones are those columns), its values
// a dense column-major block at x[px[s]], leading dimension pi[s+1] - pi[s].
#include <Eigen/Core>
#include <cstdlib>
#include <memory>
#include <vector>

namespace granpack {

// The fields of a supernodal cholmod_factor's symbolic analysis this class reads (int
// indices: cholmod_*).
struct SupernodalFactorView {
  int n = 0;
  int nsuper = 0;
  const int* super = nullptr;  // nsuper + 1
  const int* pi = nullptr;     // nsuper + 1
  const int* px = nullptr;     // nsuper + 1
  const int* s = nullptr;      // row indices
  const int* perm = nullptr;   // n: row k of L is row perm[k] of A (null: identity)
};

// CSC view of a symmetric matrix with both triangles stored (int indices).
struct SymmetricMatrixView {
  int n = 0;
  const int* outer = nullptr;  // n + 1
  const int* inner = nullptr;
  const double* values = nullptr;
};

class SinglePrecisionFactor {
 public:
  // Factorises A (both triangles stored) in floats on the symbolic supernodal analysis L
  // of its pattern (L.perm: the fill-reducing order). Returns false, and stays empty, when
  // A is not positive definite in floats (a pivot <= 0). Throws std::bad_alloc (and stays
  // empty) when the factor cannot be allocated, std::invalid_argument when A does not
  // store both triangles or has entries outside the analysed pattern. Values: the lower
  // triangle of P A P^T is read, which for an unsymmetric A mixes its two triangles.
  bool factorize(const SupernodalFactorView& L, const SymmetricMatrixView& A);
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
  // Factorisation workspace: inverse permutation, supernode of each column, local row of
  // each column in the current supernode, descendant lists, update block.
  std::vector<int> iperm_, super_of_, map_, head_, next_, lpos_, relative_;
  std::vector<float> update_;
  // Copies L's structure and sizes the solve workspace; returns the values' extent.
  std::size_t adopt_structure(const SupernodalFactorView& L);
  void reserve_values(std::size_t total);
};

}  // namespace granpack
