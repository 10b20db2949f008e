#pragma once
// The coupling of the contact network to a homogeneous strain, from the same per-contact
// blocks as the stiffness K~ of NetworkModel (network_model.hpp): the three shear strains
// are not unknowns of the model (its cell is diagonal), so their columns are formed here
// from each contact's Jacobian dF/dr times dr/deps.
//
// Strain in Voigt order m = xx, yy, zz, yz, xz, xy with engineering shears
// (eps_4 = 2 eps_yz ...): a grain at x moves affinely to (I + E) x, E = sum_m eps_m E_m,
// E_m = e_p e_p^T (m < 3) or (e_p e_q^T + e_q e_p^T) / 2 (shear, (p, q) its pair), so a
// contact's branch changes by dr = E_m r per unit eps_m.
// Stress: Omega sigma_pq = sum_c (F_p r_q + F_q r_p) / 2 (eq. (5), static), N m.
#include <Eigen/Core>

#include "quasistatic/network_model.hpp"

namespace granpack {

struct StrainColumns {
  // Xi = df~/deps at fixed q~: rows the grain unknowns of the model (dofs() - 3, the
  // cell strains excluded), 6 columns; N (per unit strain).
  Eigen::MatrixXd force;
  // G = d(Omega sigma_m)/dq~ at fixed strain: 6 rows (Voigt), grain-unknown columns; N.
  Eigen::MatrixXd stress;
  // A = d(Omega sigma_m)/deps_n at fixed q~ (the affine response, incl. the F dr term of
  // the branch change); J.
  Eigen::Matrix<double, 6, 6> affine = Eigen::Matrix<double, 6, 6>::Zero();
  // Omega sigma (Voigt), N m, and the mean normal stiffness <K_N> of the contacts, N/m.
  Eigen::Matrix<double, 6, 1> stress_volume = Eigen::Matrix<double, 6, 1>::Zero();
  double mean_k_normal = 0.0;
  int contacts = 0;
};

// Voigt index pair (p, q) of m in [0, 6): xx, yy, zz, yz, xz, xy.
void voigt_pair(int m, int& p, int& q);

// The columns at the last evaluate() of `model` (contacts, statuses and active set as
// there). The scaling of q~ and f~ is the model's: (y, a theta) and (F, M / a).
StrainColumns strain_columns(const NetworkModel& model, const Packing& packing);

// Omega sigma (Voigt, N m) of the contacts at the last evaluate() of `model`, with its
// statuses: under Stick a contact may carry |T| > mu N (the elastic response), which a
// model started afresh from the written history would project back onto the cone.
Eigen::Matrix<double, 6, 1> stress_volume(const NetworkModel& model, const Packing& packing);

}  // namespace granpack
