#pragma once
// One contact of the quasistatic (Newton) model: its forces and their exact derivatives
// with respect to the branch vector and the increment rotations of its two grains.
//
// Model of one load increment (implicit return mapping, history frozen at the start of
// the increment; paper section II.A, written with the kernels and the PairParams of
// contact/hertz_mindlin.hpp, which the DEM's step calls too):
//   r = x_j - x_i (minimum image), d = |r|, n = r/d, h = R_i + R_j - d  (overlap, m)
//   N = Hertz(h), K_N = dN/dh, K_T = alpha_T K_N                         (eq. (1)-(2))
//   arms a_i = R_i - h/2, a_j = R_j - h/2                                (as in the DEM)
// With mu > 0, the tangential force T (force on j by i, N) is
//   T0'   = T0 + w_t (n0 x T0),   w_t = (Theta_i + Theta_j) . n0 / 2   (twist, 1st order)
//   T_rot = s(h) P_n T0',         P_n = I - n n^T,  s = K_T(h)/K_T(h0) = sqrt(h/h0) when
//                                 unloading, else 1
//                                 (K_T scaling; DEM: s = min(1, sqrt(h/h0)), whose kink at
//                                 h = h0 is made a status, like stick/slip, so that the
//                                 residual is smooth while statuses are fixed)
//   du_T  = -P_n r0 - (a_i Theta_i + a_j Theta_j) x n      (displacement of j's contact
//                                                           point relative to i's, m)
//   T_tr  = T_rot - K_T du_T                                (elastic trial)
//   stick: T = T_tr;   slip: T = mu N T_tr / |T_tr|         (status fixed in an increment)
// where (T0, n0, h0, r0) are the tangential force, normal, overlap and branch vector at
// the start of the increment and Theta the grains' rotations since then (rad). The
// rotation of T0 with the pair and the twist are linearised: their error is second order
// in the rotation over one increment (transport_tangential_linear). Outputs:
//   F = N n + T   (force on j; -F on i),   M_i = -a_i n x T,   M_j = -a_j n x T.
#include <Eigen/Core>

#include "contact/hertz_mindlin.hpp"
#include "model/vec.hpp"

namespace granpack {

enum class SlipStatus : unsigned char { Stick, Slip };

// How an evaluation chooses the slip and unloading branches.
enum class StatusRule : unsigned char {
  // The statuses in IncrementStart, as given (fixed in a pass).
  Fixed,
  // Return mapping at every evaluation: slip iff |T_tr| > mu N, unloading iff h < h0 (the
  // residual is then continuous, also when a loaded contact opens).
  ReturnMapping,
};

// History of a contact at the start of the current increment.
struct IncrementStart {
  Vec3 t0 = Vec3::Zero();  // tangential force, N, in the tangent plane of n0
  Vec3 n0 = Vec3::Zero();  // unit normal
  double h0 = 0.0;         // overlap, m (0: the contact is new, T0 = 0)
  Vec3 r0 = Vec3::Zero();  // branch vector, m
  SlipStatus status = SlipStatus::Stick;
  bool unloading = false;  // scale T0 by K_T(h)/K_T(h0) (consistent when h < h0)
};

// Jacobian columns: d/d[r (3), Theta_i (3), Theta_j (3)]; rows: [F (3), M_i (3), M_j (3)].
using ContactJacobian = Eigen::Matrix<double, 9, 9>;

struct ContactState {
  bool touching = false;       // h > 0; all else is zero when false
  Vec3 normal = Vec3::Zero();  // n
  double overlap = 0.0;        // h, m
  double normal_force = 0.0;   // N, N
  double k_normal = 0.0;       // K_N, N/m
  Vec3 tangential = Vec3::Zero();  // T, N
  Vec3 trial = Vec3::Zero();       // T_tr, N (return-mapping test: |T_tr| vs mu N)
  bool sliding = false;            // the slip branch was used
  bool unloading = false;          // the K_T scaling branch was used
  Vec3 force = Vec3::Zero();       // F = N n + T
  Vec3 moment_i = Vec3::Zero(), moment_j = Vec3::Zero();  // N m
};

// Evaluates the contact at branch r and rotations theta_i, theta_j, with the statuses chosen
// by `rule`; fills `jac` (exact derivatives of the model above) when not null. `law`: the
// pair's constants (eff_mass and damping unused). R_i, R_j: radii, m. `overlap` is
// h = R_i + R_j - |r|, given by the caller when it knows it better than the difference of
// doubles (Packing::overlap: to ~ulp(h), the round-off floor of tight equilibria).
ContactState evaluate_contact(const PairParams& law, double radius_i, double radius_j,
                              const Vec3& r, double overlap, const Vec3& theta_i,
                              const Vec3& theta_j, const IncrementStart& start, StatusRule rule,
                              ContactJacobian* jac);

// The same with h = R_i + R_j - |r| in plain double arithmetic.
inline ContactState evaluate_contact(const PairParams& law, double radius_i, double radius_j,
                                     const Vec3& r, const Vec3& theta_i, const Vec3& theta_j,
                                     const IncrementStart& start, StatusRule rule,
                                     ContactJacobian* jac) {
  return evaluate_contact(law, radius_i, radius_j, r, radius_i + radius_j - r.norm(), theta_i,
                          theta_j, start, rule, jac);
}

}  // namespace granpack
