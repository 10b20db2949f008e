#pragma once
// Elastic moduli of a periodic equilibrium state from the stiffness of its contact
// network (Agnolin & Roux, paper III, PRE 76 061304, section II; docs/analysis.md
// "Elastic moduli").
//
// Convention: C is the tangent of the Cauchy stress against the small-strain tensor, in
// the sign of elasticity (tensile stress s = -sigma positive, extension positive), Voigt
// order xx, yy, zz, yz, xz, xy with engineering shears (eps_4 = 2 eps_yz ...), Pa:
//   d s_m = C_mn d eps_n,   sigma = (1/Omega) sum_c F_c (x) r_c  (eq. (5), static; P > 0).
// Static condensation (the grains relax, non-affinely, at each homogeneous strain):
//   C = -(1/Omega) (A + G K~^-1 Xi) + sigma_m delta_n          (delta_n = 1 for n < 3)
// with K~ the backbone's stiffness (NetworkModel, one grain pinned: translations removed,
// the cell fixed), Xi = df~/deps and G = d(Omega sigma)/dq~ its strain columns and A the
// affine d(Omega sigma)/deps (strain_columns.hpp). For a conservative network G = Xi^T
// and C = C_affine - Xi^T K~^-1 Xi / Omega. The last term of C is the change of volume,
// d Omega / Omega = tr(d eps) (the pre-stress term -s_m delta_n of the Cauchy tangent);
// the geometric terms N/d P_n of every contact are inside K~, Xi, G and A.
// Isotropic averages (Voigt averages of the tensor), Pa:
//   K = (C11 + C22 + C33 + 2 (C12 + C13 + C23)) / 9
//   G = ((C11 + C22 + C33) - (C12 + C13 + C23) + 3 (C44 + C55 + C66)) / 15
// with C_mn (m != n) the symmetrised (C_mn + C_nm) / 2; K_V, G_V the same of C_affine.
#include <Eigen/Core>
#include <Eigen/Sparse>
#include <string>
#include <vector>

#include "analysis/equilibrium.hpp"
#include "model/packing.hpp"
#include "moduli/moduli_options.hpp"

namespace granpack {

using Matrix6 = Eigen::Matrix<double, 6, 6>;

struct ElasticModuli {
  bool rigid = false;          // backbone stiffness positive definite: moduli below valid
  std::string message;         // why not rigid (empty when rigid)
  Matrix6 stiffness = Matrix6::Zero();  // C, Pa
  Matrix6 affine = Matrix6::Zero();     // C_affine (no relaxation), Pa
  double bulk = 0.0, shear = 0.0;              // K, G, Pa
  double bulk_voigt = 0.0, shear_voigt = 0.0;  // K_V, G_V, Pa
  // Stability certificate: lowest eigenvalues of the backbone stiffness's symmetric
  // part, N/m, and the mean contact stiffness <K_N> they compare with, N/m.
  std::vector<double> eigenvalues;
  bool positive_definite = false;
  double mean_contact_stiffness = 0.0;
  // The state as evaluated: equilibrium residuals (paper I criteria) and backbone.
  EquilibriumReport residual;
  Eigen::Matrix<double, 6, 1> stress = Eigen::Matrix<double, 6, 1>::Zero();  // sigma, Pa
  int rattlers = 0, contacts = 0, unknowns = 0;
  int trivial_mechanisms = 0;  // two-contact grains' free rotations, stiffened (see below)
  // Wall time, s: network and strain columns, factorisation, the 6 solves, eigenvalues.
  double assembly_seconds = 0, factorization_seconds = 0, solve_seconds = 0,
         eigen_seconds = 0;
};

ElasticModuli elastic_moduli(const Packing& packing, const ModuliOptions& options = {});

// The unknowns of the condensation, by the quasistatic layer's rule (select_unknowns,
// quasistatic/unknowns.hpp, as prepare_backbone): the backbone of the state q (contacts
// above threshold <N>), every rattler of the count left out and moved out of contact
// (a rattler left touching would hold its neighbours like a support moving affinely; a
// caged one that cannot be pushed free stays out, touching), the best-connected backbone grain pinned (translations removed, as in
// Newton). Evaluates the model (no stiffness). Returns the number of rattlers, -1 when
// there is no backbone.
class NetworkModel;
int set_backbone_unknowns(NetworkModel& model, Packing& q, double threshold);

// Trivial mechanisms (mu > 0): a backbone grain with exactly two contacts turns freely
// about the line through its two contact points (its centre moving by theta u x (0 - c1)):
// its contact points stay, so no contact force does work along that motion v, whatever
// the forces: v^T K~ = 0 and v^T Xi = 0 exactly (K~ v is not 0: the geometric terms).
// Adds <K_N> v v^T to K (the grain block K_gg, v in q~ = (y, a theta), normalised): the
// solution of (K + <K_N> v v^T) x = Xi has v^T x = 0 and the moduli are those of the
// pseudo-inverse of the singular K (checked to 1e-10). Returns the number of such grains.
int stiffen_trivial_mechanisms(const NetworkModel& model, const Packing& q, double stiffness,
                               Eigen::SparseMatrix<double>& K);

// What `granpack moduli` warns of when the state is not in equilibrium by the paper's
// criterion eps_F = 1e-4 (paper I, section III.A) on the force (P a^2), moment (P a^3) or
// stress residual: the residuals and what to do. Empty when all three are below it.
std::string not_in_equilibrium_warning(const EquilibriumReport& residual);

// The isotropic averages of the formulas above, Pa.
double isotropic_bulk(const Matrix6& C);
double isotropic_shear(const Matrix6& C);

}  // namespace granpack
