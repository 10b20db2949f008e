#include "contact/contact_linearization.hpp"

#include <cmath>

#include "contact/hertz_mindlin.hpp"

namespace granpack {

namespace {

// Intermediate values of one evaluation, kept for the linearisation.
struct Frame {
  double d, h, N, KN, dKN;  // dKN = dK_N/dh = K_N / (2h) (Hertz)
  Vec3 n;
  double arm_i, arm_j;
  bool frictional, slip, unloading;
  // tangential part (mu > 0)
  Vec3 t0p;       // T0' (first-order twist)
  Vec3 pt0p;      // P_n T0'
  double s, ds;   // K_T scaling and ds/dh
  Vec3 phi;       // a_i Theta_i + a_j Theta_j
  Vec3 du;        // du_T
  double KT;
  Vec3 trial;
  double trial_norm;
  Vec3 t;
  Vec3 nxt;       // n x T
};

// The tangential force of the model in the header (mu > 0), with the DEM's kernels: the
// transport of T0 (to first order), its unloading scale, the elastic trial and the
// Coulomb return.
void tangential_force(const PairParams& law, const Vec3& theta_i, const Vec3& theta_j,
                      const IncrementStart& st, StatusRule rule, Frame& f) {
  const Vec3& n = f.n;
  const double wt = twist_about_normal(theta_i, theta_j, st.n0);
  f.t0p = twist_tangential(st.t0, st.n0, 1.0, wt);
  f.pt0p = transport_tangential_linear(st.t0, st.n0, n, wt);  // = P_n T0'
  f.KT = law.tangential_ratio * f.KN;
  f.s = 1.0;
  f.ds = 0.0;
  if (rule == StatusRule::ReturnMapping) f.unloading = f.h < st.h0;
  if (st.h0 > 0.0 && f.unloading) {
    f.s = hertz_unloading_scale(f.h, st.h0);
    f.ds = f.s / (2.0 * f.h);  // s ~ h^1/2
  }
  f.phi = f.arm_i * theta_i + f.arm_j * theta_j;
  f.du = -tangential_part(st.r0, n) +
         contact_point_spin_motion(f.arm_i, theta_i, f.arm_j, theta_j, n);
  f.trial = elastic_trial(f.pt0p, f.s, f.KT, f.du);
  f.trial_norm = f.trial.norm();
  const double limit = law.friction * f.N;
  if (rule == StatusRule::ReturnMapping) f.slip = exceeds_coulomb_limit(f.trial.squaredNorm(), limit);
  f.t = f.slip ? coulomb_projection(f.trial, f.trial_norm, limit) : f.trial;
}

// Column `col` of the Jacobian: the directional derivative of [F, M_i, M_j] along the basis
// direction `col` of (dr, dTheta_i, dTheta_j).
void jacobian_column(const PairParams& law, const Vec3& theta_i, const Vec3& theta_j,
                     const IncrementStart& st, const Frame& f, const Mat3& Pn, int col,
                     ContactJacobian& jac) {
  const Vec3& n = f.n;
  Vec3 dr = Vec3::Zero(), dti = Vec3::Zero(), dtj = Vec3::Zero();
  if (col < 3) dr[col] = 1.0;
  else if (col < 6) dti[col - 3] = 1.0;
  else dtj[col - 6] = 1.0;
  const Vec3 dn = Pn * dr / f.d;
  const double dh = -n.dot(dr);
  const double dN = f.KN * dh;
  const double darm = -0.5 * dh;
  Vec3 dt = Vec3::Zero();
  if (f.frictional) {
    const double dwt = 0.5 * (dti + dtj).dot(st.n0);
    const Vec3 dt0p = dwt * st.n0.cross(st.t0);
    const Vec3 dpt0p = dt0p - dn * n.dot(f.t0p) - n * (dn.dot(f.t0p) + n.dot(dt0p));
    const double ds = f.ds * dh;
    const Vec3 dphi = darm * (theta_i + theta_j) + f.arm_i * dti + f.arm_j * dtj;
    const Vec3 ddu = dn * n.dot(st.r0) + n * dn.dot(st.r0) - dphi.cross(n) - f.phi.cross(dn);
    const double dKT = law.tangential_ratio * f.dKN * dh;
    const Vec3 dtrial = ds * f.pt0p + f.s * dpt0p - dKT * f.du - f.KT * ddu;
    if (f.slip) {
      if (f.trial_norm > 0.0) {
        const Vec3 that = f.trial / f.trial_norm;
        dt = law.friction * dN * that +
             law.friction * f.N / f.trial_norm * (dtrial - that * that.dot(dtrial));
      }
    } else {
      dt = dtrial;
    }
  }
  const Vec3 dF = dN * n + f.N * dn + dt;
  const Vec3 dnxt = dn.cross(f.t) + n.cross(dt);
  const Vec3 dMi = -darm * f.nxt - f.arm_i * dnxt;
  const Vec3 dMj = -darm * f.nxt - f.arm_j * dnxt;
  jac.block<3, 1>(0, col) = dF;
  jac.block<3, 1>(3, col) = dMi;
  jac.block<3, 1>(6, col) = dMj;
}

}  // namespace

ContactState evaluate_contact(const PairParams& law, double Ri, double Rj, const Vec3& r,
                              double overlap, const Vec3& theta_i, const Vec3& theta_j,
                              const IncrementStart& st, StatusRule rule, ContactJacobian* jac) {
  ContactState out;
  if (jac) jac->setZero();
  Frame f;
  f.d = r.norm();
  f.h = overlap;
  if (f.h <= 0.0 || f.d == 0.0) return out;
  f.n = r / f.d;
  f.N = hertz_normal_force(law.modulus, law.eff_radius, f.h);
  f.KN = hertz_normal_stiffness(law.modulus, law.eff_radius, f.h);
  f.dKN = f.KN / (2.0 * f.h);
  f.arm_i = contact_arm(Ri, f.h);
  f.arm_j = contact_arm(Rj, f.h);
  f.frictional = law.friction > 0.0;
  f.slip = st.status == SlipStatus::Slip;
  f.unloading = st.unloading;
  f.t.setZero();
  if (f.frictional) tangential_force(law, theta_i, theta_j, st, rule, f);
  f.nxt = f.n.cross(f.t);
  out.touching = true;
  out.normal = f.n;
  out.overlap = f.h;
  out.normal_force = f.N;
  out.k_normal = f.KN;
  out.tangential = f.t;
  out.trial = f.frictional ? f.trial : Vec3(Vec3::Zero());
  out.sliding = f.frictional && f.slip;
  out.unloading = f.frictional && f.unloading && st.h0 > 0.0;
  out.force = contact_force(f.N, f.n, f.t);
  const ContactMoments m = contact_moments(f.n, f.t, f.arm_i, f.arm_j);
  out.moment_i = m.i;
  out.moment_j = m.j;
  if (!jac) return out;
  const Mat3 Pn = Mat3::Identity() - f.n * f.n.transpose();
  for (int col = 0; col < 9; ++col) jacobian_column(law, theta_i, theta_j, st, f, Pn, col, *jac);
  return out;
}

}  // namespace granpack
