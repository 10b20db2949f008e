#include "network/rigidity.hpp"

#include <Eigen/Sparse>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "model/errors.hpp"

#ifdef GRANPACK_HAVE_SUITESPARSE
#include <SuiteSparseQR.hpp>
#endif

namespace granpack {

void RigidityOptions::validate() const {
  backbone.validate();
  require_range("rigidity.sliding_tolerance", sliding_tolerance, 0.0, 1.0, true);
}

namespace {

#ifdef GRANPACK_HAVE_SUITESPARSE
using LongMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, SuiteSparse_long>;

// Columns of A that SuiteSparseQR keeps as independent: the first rank entries of its column
// permutation E, since with R requested (and a tolerance >= 0, an ordering other than
// fixed) it moves the dead columns last (spqr_trapezoidal). A tall or square.
std::vector<long> independent_columns_of(LongMatrix& A);

// SuiteSparseQR's rank estimate of A (Q and R discarded), with its default tolerance and
// METIS's ordering of A^T A (C, n = 4000, 100 MPa: 16 s and 0.63 GB against 38 s and 1.0 GB
// with the default ordering, the same rank).
long qr_rank_and_columns(LongMatrix& A, std::vector<long>* columns) {
  if (A.rows() == 0 || A.cols() == 0) return 0;
  A.makeCompressed();  // (A is tall or square: see independent_rows)
  cholmod_common cc;
  cholmod_l_start(&cc);
  cholmod_sparse a{};
  a.nrow = static_cast<size_t>(A.rows());
  a.ncol = static_cast<size_t>(A.cols());
  a.nzmax = static_cast<size_t>(A.nonZeros());
  a.p = A.outerIndexPtr();
  a.i = A.innerIndexPtr();
  a.x = A.valuePtr();
  a.stype = 0;
  a.itype = CHOLMOD_LONG;
  a.xtype = CHOLMOD_REAL;
  a.dtype = CHOLMOD_DOUBLE;
  a.sorted = 1;
  a.packed = 1;
  cholmod_sparse* R = nullptr;
  SuiteSparse_long* E = nullptr;
  const SuiteSparse_long r =
      SuiteSparseQR<double>(SPQR_ORDERING_METIS, SPQR_DEFAULT_TOL, 0, &a, &R, &E, &cc);
  if (columns && r >= 0) {
    columns->resize(static_cast<std::size_t>(r));
    for (SuiteSparse_long k = 0; k < r; ++k) (*columns)[k] = E ? static_cast<long>(E[k]) : k;
  }
  if (R) cholmod_l_free_sparse(&R, &cc);
  if (E) cholmod_l_free(a.ncol, sizeof(SuiteSparse_long), E, &cc);
  const int status = cc.status;
  cholmod_l_finish(&cc);
  if (r < 0 || status < CHOLMOD_OK)
    throw InputError("rigidity: SuiteSparseQR failed (status " + std::to_string(status) + ")");
  return static_cast<long>(r);
}

long qr_rank(LongMatrix& A) { return qr_rank_and_columns(A, nullptr); }

std::vector<long> independent_columns_of(LongMatrix& A) {
  std::vector<long> c;
  if (A.rows() == 0 || A.cols() == 0) return c;
  qr_rank_and_columns(A, &c);
  return c;
}
#endif

}  // namespace

std::vector<int> independent_rows(const Eigen::SparseMatrix<double>& A) {
#ifndef GRANPACK_HAVE_SUITESPARSE
  (void)A;
  throw InputError("independent_rows: this build has no SuiteSparse (SPQR)");
#else
  if (A.rows() > A.cols())
    throw InputError("independent_rows: more rows (" + std::to_string(A.rows()) +
                     ") than columns (" + std::to_string(A.cols()) + ")");
  LongMatrix At(A.transpose());
  std::vector<int> rows;
  for (long c : independent_columns_of(At)) rows.push_back(static_cast<int>(c));
  std::sort(rows.begin(), rows.end());
  return rows;
#endif
}

void tangent_basis(const Vec3& n, Vec3& t1, Vec3& t2) {
  const Vec3 e = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  t1 = n.cross(e).normalized();
  t2 = n.cross(t1);
}

EquilibriumMatrix equilibrium_matrix(const Packing& p, const ContactForces& f,
                                     const RigidityOptions& o, bool sliding_as_one) {
  o.validate();
  if (p.size() < 1) throw InputError("rigidity: empty packing");
  const Backbone b = find_backbone(p, f, o.backbone);
  const bool frictional = p.material.friction > 0.0;
  const int per_grain = frictional ? 6 : 3;
  const double a = p.mean_diameter();
  EquilibriumMatrix out;
  out.column.assign(f.size(), -1);
  std::vector<int> row(p.size(), -1);  // first equation of each backbone grain
  for (int k = 0; k < p.size(); ++k)
    if (!b.is_rattler[k]) row[k] = per_grain * out.grains++;

  // One column per force unknown: the load that a unit value of it puts on the grains (the
  // force e on j, -e on i, and on both the moment -arm n x e / a).
  std::vector<Eigen::Triplet<double>> t;
  int col = 0;
  auto add_column = [&](int i, int j, const Vec3& e, const Vec3& n, double arm_i, double arm_j) {
    for (int d = 0; d < 3; ++d) {
      if (e[d] != 0.0) {
        t.emplace_back(row[j] + d, col, e[d]);
        t.emplace_back(row[i] + d, col, -e[d]);
      }
    }
    if (frictional) {
      const Vec3 m = n.cross(e) / a;
      for (int d = 0; d < 3; ++d) {
        if (m[d] != 0.0) {
          t.emplace_back(row[j] + 3 + d, col, -arm_j * m[d]);
          t.emplace_back(row[i] + 3 + d, col, -arm_i * m[d]);
        }
      }
    }
    ++col;
  };
  for (std::size_t c = 0; c < f.size(); ++c) {
    if (!b.contact_active[c]) continue;
    const int i = f.i[c], j = f.j[c];
    const Vec3& n = f.normal[c];
    ++out.contacts;
    out.column[c] = col;
    if (!frictional) {
      add_column(i, j, n, n, 0.0, 0.0);
      continue;
    }
    const double arm_i = contact_arm(p.radius[i], f.overlap[c]), arm_j = contact_arm(p.radius[j], f.overlap[c]);
    const double N = f.normal_force[c], T = f.tangential[c].norm();
    const bool sliding = N > 0.0 && T >= (1.0 - o.sliding_tolerance) * p.material.friction * N;
    out.sliding += sliding;
    if (sliding && sliding_as_one) {
      add_column(i, j, n + f.tangential[c] / N, n, arm_i, arm_j);  // N (n + T / N)
    } else {
      Vec3 t1, t2;
      tangent_basis(n, t1, t2);
      for (const Vec3& e : {n, t1, t2}) add_column(i, j, e, n, arm_i, arm_j);
    }
  }
  out.G.resize(per_grain * out.grains, col);
  out.G.setFromTriplets(t.begin(), t.end());
  return out;
}

RigidityReport rigidity(const Packing& p, const ContactForces& f, const RigidityOptions& o) {
  o.validate();
  if (p.size() < 1) throw InputError("rigidity: empty packing");
#ifndef GRANPACK_HAVE_SUITESPARSE
  (void)f;
  throw InputError(
      "rigidity: this build has no SuiteSparse (SPQR); install libsuitesparse-dev "
      "and rebuild");
#else
  const auto t0 = std::chrono::steady_clock::now();
  // rank G = rank G^T; SuiteSparseQR's estimate is taken of the tall one (more rows than
  // columns): on the wide one it overestimates (D, n = 150: 830 against the 828 of a dense
  // SVD; C, n = 4000: 6 mechanisms where 34 grains on two contacts make at least 37).
  auto rank_of = [](const Eigen::SparseMatrix<double>& G) {
    LongMatrix M = G.rows() >= G.cols() ? LongMatrix(G) : LongMatrix(G.transpose());
    return qr_rank(M);
  };
  const EquilibriumMatrix full = equilibrium_matrix(p, f, o, false);
  RigidityReport r;
  r.grains = full.grains;
  r.contacts = full.contacts;
  r.sliding = full.sliding;
  r.unknowns = full.G.cols();
  r.dofs = full.G.rows();
  r.rank = rank_of(full.G);
  r.force_indeterminacy = r.unknowns - r.rank;
  r.mechanisms = r.dofs - r.rank;
  if (r.sliding > 0) {
    const EquilibriumMatrix one = equilibrium_matrix(p, f, o, true);
    r.unknowns_sliding = one.G.cols();
    r.rank_sliding = rank_of(one.G);
  } else {
    r.unknowns_sliding = r.unknowns;
    r.rank_sliding = r.rank;
  }
  r.force_indeterminacy_sliding = r.unknowns_sliding - r.rank_sliding;
  r.mechanisms_sliding = r.dofs - r.rank_sliding;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
#endif
}

}  // namespace granpack
