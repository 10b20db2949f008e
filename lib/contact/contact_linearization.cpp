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
  // tangential part (mu > 0)
  Vec3 t0p;       // T0'
  Vec3 pt0p;      // P_n T0'
  double s, ds;   // K_T scaling and ds/dh
  Vec3 phi;       // a_i Theta_i + a_j Theta_j
  Vec3 du;        // du_T
  double KT;
  Vec3 trial;
  double trial_norm;
  Vec3 t;
};

}  // namespace

ContactState evaluate_contact(const ContactLaw& law, double Ri, double Rj, const Vec3& r,
                              double overlap, const Vec3& theta_i, const Vec3& theta_j,
                              const IncrementStart& st, ContactJacobian* jac) {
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
  f.arm_i = Ri - 0.5 * f.h;
  f.arm_j = Rj - 0.5 * f.h;
  const bool frictional = law.friction > 0.0;
  const Vec3& n = f.n;
  bool slip = st.status == SlipStatus::Slip, unloading = st.unloading;
  f.t.setZero();
  if (frictional) {
    const double wt = 0.5 * (theta_i + theta_j).dot(st.n0);
    f.t0p = st.t0 + wt * st.n0.cross(st.t0);
    f.pt0p = f.t0p - n * n.dot(f.t0p);
    f.s = 1.0;
    f.ds = 0.0;
    if (law.return_mapping) unloading = f.h < st.h0;
    if (st.h0 > 0.0 && unloading) {
      f.s = std::sqrt(f.h / st.h0);
      f.ds = f.s / (2.0 * f.h);
    }
    f.phi = f.arm_i * theta_i + f.arm_j * theta_j;
    f.du = -(st.r0 - n * n.dot(st.r0)) - f.phi.cross(n);
    f.KT = law.tangential_ratio * f.KN;
    f.trial = f.s * f.pt0p - f.KT * f.du;
    f.trial_norm = f.trial.norm();
    if (law.return_mapping) slip = f.trial_norm > law.friction * f.N;
    if (slip) {
      f.t = f.trial_norm > 0.0 ? Vec3(law.friction * f.N / f.trial_norm * f.trial)
                               : Vec3(Vec3::Zero());
    } else {
      f.t = f.trial;
    }
  }
  out.touching = true;
  out.normal = n;
  out.overlap = f.h;
  out.normal_force = f.N;
  out.k_normal = f.KN;
  out.tangential = f.t;
  out.trial = frictional ? f.trial : Vec3(Vec3::Zero());
  out.sliding = frictional && slip;
  out.unloading = frictional && unloading && st.h0 > 0.0;
  out.force = f.N * n + f.t;
  const Vec3 nxt = n.cross(f.t);
  out.moment_i = -f.arm_i * nxt;
  out.moment_j = -f.arm_j * nxt;
  if (!jac) return out;

  // Directional derivative along (dr, dth_i, dth_j), one basis direction per column.
  const Mat3 Pn = Mat3::Identity() - n * n.transpose();
  for (int col = 0; col < 9; ++col) {
    Vec3 dr = Vec3::Zero(), dti = Vec3::Zero(), dtj = Vec3::Zero();
    if (col < 3) dr[col] = 1.0;
    else if (col < 6) dti[col - 3] = 1.0;
    else dtj[col - 6] = 1.0;
    const Vec3 dn = Pn * dr / f.d;
    const double dh = -n.dot(dr);
    const double dN = f.KN * dh;
    const double darm = -0.5 * dh;
    Vec3 dt = Vec3::Zero();
    if (frictional) {
      const double dwt = 0.5 * (dti + dtj).dot(st.n0);
      const Vec3 dt0p = dwt * st.n0.cross(st.t0);
      const Vec3 dpt0p = dt0p - dn * n.dot(f.t0p) - n * (dn.dot(f.t0p) + n.dot(dt0p));
      const double ds = f.ds * dh;
      const Vec3 dphi = darm * (theta_i + theta_j) + f.arm_i * dti + f.arm_j * dtj;
      const Vec3 ddu = dn * n.dot(st.r0) + n * dn.dot(st.r0) - dphi.cross(n) - f.phi.cross(dn);
      const double dKT = law.tangential_ratio * f.dKN * dh;
      const Vec3 dtrial = ds * f.pt0p + f.s * dpt0p - dKT * f.du - f.KT * ddu;
      if (slip) {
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
    const Vec3 dMi = -darm * nxt - f.arm_i * dnxt;
    const Vec3 dMj = -darm * nxt - f.arm_j * dnxt;
    jac->block<3, 1>(0, col) = dF;
    jac->block<3, 1>(3, col) = dMi;
    jac->block<3, 1>(6, col) = dMj;
  }
  return out;
}

}  // namespace granpack
