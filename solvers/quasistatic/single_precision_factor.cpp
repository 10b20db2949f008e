#include "quasistatic/single_precision_factor.hpp"

#include <algorithm>
#include <new>
#include <stdexcept>

#include "quasistatic/huge_page_allocator.hpp"

// The kernels below are compiled twice, for x86-64-v3 (AVX2, FMA) and for the baseline
// ISA, and the loader picks one by the CPU's features (GCC's target_clones): OpenBLAS,
// which does the double solves, picks its kernels per CPU in the same way. The sums are
// split over vector lanes (`omp simd`): a fixed order for a given clone, the same bits
// on every run of one machine.
#ifdef _OPENMP
#define GRANPACK_PRAGMA(x) _Pragma(#x)
#define GRANPACK_SIMD_SUM(...) GRANPACK_PRAGMA(omp simd reduction(+ : __VA_ARGS__))
#else
#define GRANPACK_SIMD_SUM(...)
#endif
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define GRANPACK_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define GRANPACK_CLONES
#endif

// Single-precision BLAS and LAPACK (Fortran interface; the trailing lengths are those of
// the character arguments, gfortran's convention).
extern "C" {
void ssyrk_(const char* uplo, const char* trans, const int* n, const int* k, const float* alpha,
            const float* a, const int* lda, const float* beta, float* c, const int* ldc,
            std::size_t, std::size_t);
void sgemm_(const char* ta, const char* tb, const int* m, const int* n, const int* k,
            const float* alpha, const float* a, const int* lda, const float* b, const int* ldb,
            const float* beta, float* c, const int* ldc, std::size_t, std::size_t);
void strsm_(const char* side, const char* uplo, const char* ta, const char* diag, const int* m,
            const int* n, const float* alpha, const float* a, const int* lda, float* b,
            const int* ldb, std::size_t, std::size_t, std::size_t, std::size_t);
void spotrf_(const char* uplo, const int* n, float* a, const int* lda, int* info, std::size_t);
}

namespace granpack {

namespace {

// C (lower triangle, n x n) = A A^T, A n x k.
void blas_ssyrk_lower(int n, int k, const float* A, int lda, float* C, int ldc) {
  const float one = 1.0f, zero = 0.0f;
  ssyrk_("L", "N", &n, &k, &one, A, &lda, &zero, C, &ldc, 1, 1);
}

// C (m x n) = A B^T, A m x k, B n x k.
void blas_sgemm_nt(int m, int n, int k, const float* A, int lda, const float* B, int ldb,
                   float* C, int ldc) {
  const float one = 1.0f, zero = 0.0f;
  sgemm_("N", "T", &m, &n, &k, &one, A, &lda, B, &ldb, &zero, C, &ldc, 1, 1);
}

// B (m x n) = B L^-T, L n x n lower triangular.
void blas_strsm_right_lower_t(int m, int n, const float* L, int ldl, float* B, int ldb) {
  const float one = 1.0f;
  strsm_("R", "L", "T", "N", &m, &n, &one, L, &ldl, B, &ldb, 1, 1, 1, 1);
}

// A (n x n, lower) = its Cholesky factor; false when a pivot is not positive.
bool lapack_spotrf_lower(int n, float* A, int lda) {
  int info = 0;
  spotrf_("L", &n, A, &lda, &info, 1);
  return info == 0;
}

// Forward solve of one supernode, column-major block of ld = nscol + nbelow rows: y1 =
// L1^-1 y1 (L1: the nscol x nscol lower-triangular diagonal block), g = L2 y1 (L2: the
// nbelow rows under it). Columns four at a time: the small triangle of the four, then
// one pass over the rows below it, which updates y (rows < nscol) and g (the rest) with
// all four columns, so that y and g are read once per four columns of L.
GRANPACK_CLONES
void forward_block(const float* L, int ld, int nscol, int nbelow, double* y, double* g) {
  for (int r = 0; r < nbelow; ++r) g[r] = 0.0;
  int j = 0;
  for (; j + 4 <= nscol; j += 4) {
    const float* c0 = L + static_cast<std::size_t>(j) * ld;
    const float* c1 = c0 + ld;
    const float* c2 = c1 + ld;
    const float* c3 = c2 + ld;
    const double y0 = y[j] / c0[j];
    const double y1 = (y[j + 1] - c0[j + 1] * y0) / c1[j + 1];
    const double y2 = (y[j + 2] - c0[j + 2] * y0 - c1[j + 2] * y1) / c2[j + 2];
    const double y3 = (y[j + 3] - c0[j + 3] * y0 - c1[j + 3] * y1 - c2[j + 3] * y2) / c3[j + 3];
    y[j] = y0;
    y[j + 1] = y1;
    y[j + 2] = y2;
    y[j + 3] = y3;
    for (int i = j + 4; i < nscol; ++i) y[i] -= c0[i] * y0 + c1[i] * y1 + c2[i] * y2 + c3[i] * y3;
    const float *o0 = c0 + nscol, *o1 = c1 + nscol, *o2 = c2 + nscol, *o3 = c3 + nscol;
    for (int r = 0; r < nbelow; ++r) g[r] += o0[r] * y0 + o1[r] * y1 + o2[r] * y2 + o3[r] * y3;
  }
  for (; j < nscol; ++j) {
    const float* c = L + static_cast<std::size_t>(j) * ld;
    const double yj = y[j] / c[j];
    y[j] = yj;
    for (int i = j + 1; i < nscol; ++i) y[i] -= c[i] * yj;
    const float* o = c + nscol;
    for (int r = 0; r < nbelow; ++r) g[r] += o[r] * yj;
  }
}

// sum_i a[i] b[i] over [from, to) of a column and a vector.
GRANPACK_CLONES
double dot(const float* a, const double* b, int from, int to) {
  double s = 0.0;
  GRANPACK_SIMD_SUM(s)
  for (int i = from; i < to; ++i) s += a[i] * b[i];
  return s;
}

// Backward solve of one supernode: z1 = L1^-T (z1 - L2^T g), g the gathered rows below.
// Columns four at a time from the last group: their sums over the rows below the group
// (z for rows < nscol, g for the rest) in one pass, then the small triangle.
GRANPACK_CLONES
void backward_block(const float* L, int ld, int nscol, int nbelow, double* z, const double* g) {
  const int tail = nscol % 4;
  for (int j = nscol - 1; j >= nscol - tail; --j) {
    const float* c = L + static_cast<std::size_t>(j) * ld;
    z[j] = (z[j] - dot(c, z, j + 1, nscol) - dot(c + nscol, g, 0, nbelow)) / c[j];
  }
  for (int j = nscol - tail - 4; j >= 0; j -= 4) {
    const float* c0 = L + static_cast<std::size_t>(j) * ld;
    const float* c1 = c0 + ld;
    const float* c2 = c1 + ld;
    const float* c3 = c2 + ld;
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    GRANPACK_SIMD_SUM(s0, s1, s2, s3)
    for (int i = j + 4; i < nscol; ++i) {
      const double zi = z[i];
      s0 += c0[i] * zi;
      s1 += c1[i] * zi;
      s2 += c2[i] * zi;
      s3 += c3[i] * zi;
    }
    const float *o0 = c0 + nscol, *o1 = c1 + nscol, *o2 = c2 + nscol, *o3 = c3 + nscol;
    GRANPACK_SIMD_SUM(s0, s1, s2, s3)
    for (int r = 0; r < nbelow; ++r) {
      const double gr = g[r];
      s0 += o0[r] * gr;
      s1 += o1[r] * gr;
      s2 += o2[r] * gr;
      s3 += o3[r] * gr;
    }
    const double z3 = (z[j + 3] - s3) / c3[j + 3];
    const double z2 = (z[j + 2] - s2 - c2[j + 3] * z3) / c2[j + 2];
    const double z1 = (z[j + 1] - s1 - c1[j + 2] * z2 - c1[j + 3] * z3) / c1[j + 1];
    const double z0 = (z[j] - s0 - c0[j + 1] * z1 - c0[j + 2] * z2 - c0[j + 3] * z3) / c0[j];
    z[j] = z0;
    z[j + 1] = z1;
    z[j + 2] = z2;
    z[j + 3] = z3;
  }
}

}  // namespace

std::size_t SinglePrecisionFactor::adopt_structure(const SupernodalFactorView& L) {
  const int ns = L.nsuper;
  super_.assign(L.super, L.super + ns + 1);
  pi_.assign(L.pi, L.pi + ns + 1);
  px_.assign(L.px, L.px + ns + 1);
  rows_.assign(L.s, L.s + pi_[ns]);
  if (L.perm) {
    perm_.assign(L.perm, L.perm + L.n);
  } else {
    perm_.resize(L.n);
    for (int k = 0; k < L.n; ++k) perm_[k] = k;
  }
  // The blocks' own extents (CHOLMOD may leave slack after the last one).
  std::size_t total = 0;
  int widest = 0;
  for (int s = 0; s < ns; ++s) {
    const int nsrow = pi_[s + 1] - pi_[s], nscol = super_[s + 1] - super_[s];
    total = std::max(total, static_cast<std::size_t>(px_[s]) + static_cast<std::size_t>(nsrow) * nscol);
    widest = std::max(widest, nsrow - nscol);
  }
  work_.resize(L.n);
  gather_.resize(widest);
  return total;
}

void SinglePrecisionFactor::reserve_values(std::size_t total) {
  if (total <= capacity_) return;
  values_.reset();
  capacity_ = 0;
  values_.reset(static_cast<float*>(huge_page_malloc(total * sizeof(float))));
  if (!values_) throw std::bad_alloc();
  capacity_ = total;
}

bool SinglePrecisionFactor::factorize(const SupernodalFactorView& L, const SymmetricMatrixView& A) {
  n_ = 0;  // empty until the factorisation is complete
  const int n = L.n, ns = L.nsuper;
  reserve_values(adopt_structure(L));
  float* x = values_.get();
  iperm_.resize(n);
  for (int k = 0; k < n; ++k) iperm_[perm_[k]] = k;
  super_of_.resize(n);
  std::size_t update_size = 0;
  for (int s = 0; s < ns; ++s) {
    for (int k = super_[s]; k < super_[s + 1]; ++k) super_of_[k] = s;
    const std::size_t below = pi_[s + 1] - pi_[s] - (super_[s + 1] - super_[s]);
    update_size = std::max(update_size, below * below);  // an update C is at most this
  }
  update_.resize(update_size);
  map_.assign(n, 0);
  head_.assign(ns, -1);
  next_.assign(ns, -1);
  lpos_.assign(ns, 0);
  relative_.resize(gather_.size());
  float* C = update_.data();
  long lower = 0, upper = 0;  // off-diagonal entries of P A P^T below / above the diagonal
  const char* const not_analysed =
      "single-precision factorisation: the matrix is not the symmetric one analysed (both "
      "triangles stored, the pattern of the analysis)";

  for (int s = 0; s < ns; ++s) {
    const int k1 = super_[s], k2 = super_[s + 1], nscol = k2 - k1;
    const int psi = pi_[s], nsrow = pi_[s + 1] - psi;
    float* Ls = x + px_[s];
    for (int i = 0; i < nsrow; ++i) map_[rows_[psi + i]] = i;
    // Ls = the columns k1..k2-1 of P A P^T on and below the diagonal: entry (i', k) of
    // P A P^T is A(perm[i'], perm[k]).
    std::fill(Ls, Ls + static_cast<std::size_t>(nsrow) * nscol, 0.0f);
    for (int k = k1; k < k2; ++k) {
      float* col = Ls + static_cast<std::size_t>(k - k1) * nsrow;
      const int j = perm_[k];
      for (int p = A.outer[j]; p < A.outer[j + 1]; ++p) {
        const int i = iperm_[A.inner[p]];
        if (i < k) {
          ++upper;
          continue;
        }
        lower += i > k;
        const int local = map_[i];
        // map_ holds stale entries for rows outside s: refuse those, never write through.
        if (local >= nsrow || rows_[psi + local] != i) throw std::invalid_argument(not_analysed);
        col[local] = static_cast<float>(A.values[p]);
      }
    }
    // Ls -= L_d L_d^T over every finished supernode d with rows in k1..k2-1 (left-looking:
    // d waits in the list of the supernode of its next row; lpos_[d], that row's offset).
    for (int d = head_[s]; d >= 0;) {
      const int dnext = next_[d];
      const int pdi = pi_[d], ndrow = pi_[d + 1] - pdi, ndcol = super_[d + 1] - super_[d];
      const int pdi1 = pdi + lpos_[d];
      int pdi2 = pdi1;
      while (pdi2 < pdi + ndrow && rows_[pdi2] < k2) ++pdi2;
      const int ndrow1 = pdi2 - pdi1, ndrow2 = pdi + ndrow - pdi1, ndrow3 = ndrow2 - ndrow1;
      // C (ndrow2 x ndrow1) = L_d[rows pdi1.., :] L_d[rows pdi1..pdi2, :]^T (lower part).
      const float* Ld = x + px_[d] + (pdi1 - pdi);
      blas_ssyrk_lower(ndrow1, ndcol, Ld, ndrow, C, ndrow2);
      if (ndrow3 > 0) blas_sgemm_nt(ndrow3, ndrow1, ndcol, Ld + ndrow1, ndrow, Ld, ndrow, C + ndrow1, ndrow2);
      for (int i = 0; i < ndrow2; ++i) relative_[i] = map_[rows_[pdi1 + i]];
      for (int jj = 0; jj < ndrow1; ++jj) {
        float* col = Ls + static_cast<std::size_t>(rows_[pdi1 + jj] - k1) * nsrow;
        const float* c = C + static_cast<std::size_t>(jj) * ndrow2;
        for (int i = jj; i < ndrow2; ++i) col[relative_[i]] -= c[i];
      }
      lpos_[d] = pdi2 - pdi;
      if (lpos_[d] < ndrow) {  // on to the supernode of d's next row
        const int a = super_of_[rows_[pdi2]];
        next_[d] = head_[a];
        head_[a] = d;
      }
      d = dnext;
    }
    head_[s] = -1;
    // Ls = [L1; L2]: L1 L1^T = its diagonal block, L2 = (block below) L1^-T.
    if (!lapack_spotrf_lower(nscol, Ls, nsrow)) return false;
    if (nsrow > nscol) {
      blas_strsm_right_lower_t(nsrow - nscol, nscol, Ls, nsrow, Ls + nscol, nsrow);
      lpos_[s] = nscol;
      const int a = super_of_[rows_[psi + nscol]];
      next_[s] = head_[a];
      head_[a] = s;
    }
  }
  if (lower != upper) throw std::invalid_argument(not_analysed);
  n_ = n;
  return true;
}

void SinglePrecisionFactor::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  const int ns = static_cast<int>(super_.size()) - 1;
  double* w = work_.data();
  double* g = gather_.data();
  for (int k = 0; k < n_; ++k) w[k] = b[perm_[k]];
  // Forward: L y = P b, supernode by supernode, each scattering its L2 y1 into w.
  for (int s = 0; s < ns; ++s) {
    const int k1 = super_[s], nscol = super_[s + 1] - k1;
    const int nsrow = pi_[s + 1] - pi_[s], nbelow = nsrow - nscol;
    forward_block(values_.get() + px_[s], nsrow, nscol, nbelow, w + k1, g);
    const int* below = rows_.data() + pi_[s] + nscol;
    for (int r = 0; r < nbelow; ++r) w[below[r]] -= g[r];
  }
  // Backward: L^T z = y, supernodes in reverse order.
  for (int s = ns - 1; s >= 0; --s) {
    const int k1 = super_[s], nscol = super_[s + 1] - k1;
    const int nsrow = pi_[s + 1] - pi_[s], nbelow = nsrow - nscol;
    const int* below = rows_.data() + pi_[s] + nscol;
    for (int r = 0; r < nbelow; ++r) g[r] = w[below[r]];
    backward_block(values_.get() + px_[s], nsrow, nscol, nbelow, w + k1, g);
  }
  x.resize(n_);
  for (int k = 0; k < n_; ++k) x[perm_[k]] = w[k];
}

}  // namespace granpack
