#pragma once
// Rigidity of a contact network: its degree of force indeterminacy and its mechanisms,
// from the rank of the equilibrium matrix (DESIGN.md, solvers/network; the isostaticity
// counts of paper I).
//
// The network is the backbone (analysis/backbone.hpp: rattlers out, contacts above the
// force threshold) in the fixed periodic cell. Unknowns and equations:
//   mu = 0: one force per contact (N along n); three force balances per backbone grain;
//   mu > 0: three per contact (N and two tangential components); three force and three
//           moment balances per grain (arms (R - h/2) n; moments in units of a, so that
//           every entry of the matrix is O(1)).
// G (equations x unknowns) maps contact forces to the net loads of the grains; G^T maps
// grain displacements (and rotations a theta) to the relative displacements at the
// contacts. With r = rank G:
//   force indeterminacy (hyperstaticity) h = N_f - r: the dimension of the contact forces
//     that balance every grain with no load (self-stresses);
//   mechanisms k = N_dof - r: the motions that deform no contact to first order, of which 3
//     are translations of the whole packing,
// so N_f - N_dof = h - k (Maxwell's count, exact). An equilibrium under pressure in a
// fixed periodic cell is itself a self-stress (its forces balance every grain with no
// load), so h >= 1; an isostatic backbone has h = 1 and k = 3.
// With friction, a sliding contact (|T| >= (1 - sliding_tolerance) mu N) can count as one
// unknown instead of three, its force N (n + mu t), t = T / |T| the direction it slides
// against: the `_sliding` figures are that count.
// The rank is SuiteSparseQR's estimate (Heath's method, not a full rank-revealing QR), with
// its default tolerance 20 (m + n) eps max_j |column j| (Davis, ACM TOMS 38(1), 2011), taken
// of whichever of G and G^T is tall: tested against a dense SVD (tests/test_rigidity.cpp).
#include <Eigen/Sparse>
#include <vector>

#include "analysis/backbone.hpp"
#include "contact/static_forces.hpp"
#include "model/packing.hpp"

namespace granpack {

struct RigidityOptions {
  BackboneOptions backbone;         // which contacts and grains form the network
  double sliding_tolerance = 1e-6;  // |T| >= (1 - this) mu N: sliding. Range [0, 1).
  void validate() const;
};

struct RigidityReport {
  int grains = 0;                // backbone grains n_b
  int contacts = 0;              // backbone contacts N_c
  int sliding = 0;               // of them, at the Coulomb limit (mu > 0)
  long unknowns = 0;             // N_f: N_c (mu = 0) or 3 N_c
  long dofs = 0;                 // N_dof: 3 n_b (mu = 0) or 6 n_b
  long rank = 0;                 // rank G
  long force_indeterminacy = 0;  // h = N_f - rank
  long mechanisms = 0;           // k = N_dof - rank (3 of them translations)
  // Sliding contacts as one unknown each (mu > 0; equal to the above when none slides).
  long unknowns_sliding = 0;
  long rank_sliding = 0;
  long force_indeterminacy_sliding = 0;
  long mechanisms_sliding = 0;
  double seconds = 0.0;  // of the rank computations
};

// G of the backbone (rows: 3 or 6 per backbone grain in index order; columns: the force
// unknowns of the backbone contacts in ContactForces order, N then two tangential
// components, or one for a sliding contact when sliding_as_one). Throws InputError on
// invalid options or an empty packing.
struct EquilibriumMatrix {
  Eigen::SparseMatrix<double> G;
  int grains = 0, contacts = 0, sliding = 0;
  std::vector<int> column;  // per ContactForces row: its first column (N), -1 off the backbone
};
EquilibriumMatrix equilibrium_matrix(const Packing& packing, const ContactForces& forces,
                                     const RigidityOptions& options, bool sliding_as_one);

// Rows of A (no more rows than columns) that SuiteSparseQR finds independent, sorted: a
// basis of its row space (by QR of A^T, tall). Throws InputError without SuiteSparse.
std::vector<int> independent_rows(const Eigen::SparseMatrix<double>& A);

// The tangential directions of G's columns for a contact of normal n: n, t1, t2 is an
// orthonormal basis.
void tangent_basis(const Vec3& n, Vec3& t1, Vec3& t2);

// Throws InputError on invalid options, an empty packing, or a build without SuiteSparse.
RigidityReport rigidity(const Packing& packing, const ContactForces& forces,
                        const RigidityOptions& options = {});

}  // namespace granpack
