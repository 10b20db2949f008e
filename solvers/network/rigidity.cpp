#include "network/rigidity.hpp"

#include <chrono>
#include <cmath>
#include <vector>

#include <Eigen/Sparse>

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

// SuiteSparseQR's rank estimate of A (Q and R discarded), with its default tolerance.
long qr_rank(LongMatrix& A) {
  if (A.rows() == 0 || A.cols() == 0) return 0;
  A.makeCompressed();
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
      SuiteSparseQR<double>(SPQR_ORDERING_DEFAULT, SPQR_DEFAULT_TOL, 0, &a, &R, &E, &cc);
  if (R) cholmod_l_free_sparse(&R, &cc);
  if (E) cholmod_l_free(a.ncol, sizeof(SuiteSparse_long), E, &cc);
  const int status = cc.status;
  cholmod_l_finish(&cc);
  if (r < 0 || status < CHOLMOD_OK)
    throw InputError("rigidity: SuiteSparseQR failed (status " + std::to_string(status) + ")");
  return static_cast<long>(r);
}
#endif

// Two unit vectors completing n to an orthonormal basis.
void tangent_basis(const Vec3& n, Vec3& t1, Vec3& t2) {
  const Vec3 e = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  t1 = n.cross(e).normalized();
  t2 = n.cross(t1);
}

}  // namespace

RigidityReport rigidity(const Packing& p, const ContactForces& f, const RigidityOptions& o) {
  o.validate();
  if (p.size() < 1) throw InputError("rigidity: empty packing");
#ifndef GRANPACK_HAVE_SUITESPARSE
  (void)f;
  throw InputError("rigidity: this build has no SuiteSparse (SPQR); install libsuitesparse-dev "
                   "and rebuild");
#else
  const auto t0 = std::chrono::steady_clock::now();
  const Backbone b = find_backbone(p, f, o.backbone);
  const bool frictional = p.material.friction > 0.0;
  const int per_grain = frictional ? 6 : 3;
  const double a = p.mean_diameter();
  std::vector<int> row(p.size(), -1);  // first equation of each backbone grain
  RigidityReport r;
  for (int k = 0; k < p.size(); ++k)
    if (!b.is_rattler[k]) row[k] = per_grain * r.grains++;
  r.dofs = static_cast<long>(per_grain) * r.grains;

  // The equilibrium matrix, one column per force unknown: the load that a unit value of it
  // puts on grain j (the force e on j, -e on i, and their moments -arm n x e / a).
  std::vector<Eigen::Triplet<double, SuiteSparse_long>> full, slid;
  long col = 0, col_slid = 0;
  auto add_column = [&](std::vector<Eigen::Triplet<double, SuiteSparse_long>>& t, long c, int i,
                        int j, const Vec3& e, const Vec3& n, double arm_i, double arm_j) {
    for (int d = 0; d < 3; ++d) {
      if (e[d] != 0.0) {
        t.emplace_back(row[j] + d, c, e[d]);
        t.emplace_back(row[i] + d, c, -e[d]);
      }
    }
    if (!frictional) return;
    const Vec3 m = n.cross(e) / a;
    for (int d = 0; d < 3; ++d) {
      if (m[d] != 0.0) {
        t.emplace_back(row[j] + 3 + d, c, -arm_j * m[d]);
        t.emplace_back(row[i] + 3 + d, c, -arm_i * m[d]);
      }
    }
  };
  for (std::size_t c = 0; c < f.size(); ++c) {
    if (!b.contact_active[c]) continue;
    const int i = f.i[c], j = f.j[c];
    const Vec3& n = f.normal[c];
    ++r.contacts;
    if (!frictional) {
      add_column(full, col++, i, j, n, n, 0.0, 0.0);
      continue;
    }
    const double arm_i = p.radius[i] - 0.5 * f.overlap[c], arm_j = p.radius[j] - 0.5 * f.overlap[c];
    Vec3 t1, t2;
    tangent_basis(n, t1, t2);
    for (const Vec3& e : {n, t1, t2}) add_column(full, col++, i, j, e, n, arm_i, arm_j);
    const double N = f.normal_force[c], T = f.tangential[c].norm();
    if (N > 0.0 && T >= (1.0 - o.sliding_tolerance) * p.material.friction * N) {
      ++r.sliding;  // one unknown: N (n + T / N)
      add_column(slid, col_slid++, i, j, n + f.tangential[c] / N, n, arm_i, arm_j);
    } else {
      for (const Vec3& e : {n, t1, t2}) add_column(slid, col_slid++, i, j, e, n, arm_i, arm_j);
    }
  }
  auto rank_of = [&](const std::vector<Eigen::Triplet<double, SuiteSparse_long>>& t, long cols) {
    // QR of whichever of G and G^T has fewer columns (rank G = rank G^T).
    LongMatrix G(r.dofs, cols);
    G.setFromTriplets(t.begin(), t.end());
    if (cols <= r.dofs) return qr_rank(G);
    LongMatrix Gt = G.transpose();
    return qr_rank(Gt);
  };
  r.unknowns = col;
  r.rank = rank_of(full, col);
  r.force_indeterminacy = r.unknowns - r.rank;
  r.mechanisms = r.dofs - r.rank;
  if (frictional && r.sliding > 0) {
    r.unknowns_sliding = col_slid;
    r.rank_sliding = rank_of(slid, col_slid);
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
