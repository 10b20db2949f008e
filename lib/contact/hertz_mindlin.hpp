#pragma once
// The contact law of paper section II.A as pure functions (STYLE.md 1-2): geometry and
// history in, force (and stiffness) out. The DEM loop, the static force evaluation and the
// Newton solver all call these, so they cannot drift apart.
//
// Conventions: the normal n points from grain i to grain j; forces are those exerted by
// i on j (positive normal force = repulsive); h > 0 is the overlap (deflection).
#include <algorithm>
#include <cmath>

#include "model/material.hpp"
#include "model/vec.hpp"

namespace granpack {

// Per-pair constants, from the material and the two radii and masses.
struct PairParams {
  double modulus = 0.0;         // E~ = E/(1-nu^2), Pa
  double eff_radius = 0.0;      // R* = R_i R_j / (R_i + R_j), m (a/4 for equal spheres)
  double eff_mass = 0.0;        // m* = m_i m_j / (m_i + m_j), kg (m/2 for equal spheres)
  double tangential_ratio = 0;  // alpha_T, eq. (2)
  double friction = 0.0;        // mu
  double damping = 0.0;         // zeta

  static PairParams make(const Material& mat, double ri, double rj, double mi, double mj) {
    PairParams p;
    p.modulus = mat.effective_modulus();
    p.eff_radius = ri * rj / (ri + rj);
    p.eff_mass = mi * mj / (mi + mj);
    p.tangential_ratio = mat.tangential_ratio();
    p.friction = mat.friction;
    p.damping = mat.damping;
    return p;
  }
};

// Hertz, eq. (1): N = (2/3) E~ sqrt(R*) h^(3/2), N. For equal spheres of diameter a,
// R* = a/4 and this is N = E~ sqrt(a)/3 h^(3/2).
inline double hertz_normal_force(double modulus, double eff_radius, double overlap) {
  if (overlap <= 0.0) return 0.0;
  return (2.0 / 3.0) * modulus * std::sqrt(eff_radius * overlap) * overlap;
}

// K_N = dN/dh = E~ sqrt(R* h), N/m.
inline double hertz_normal_stiffness(double modulus, double eff_radius, double overlap) {
  if (overlap <= 0.0) return 0.0;
  return modulus * std::sqrt(eff_radius * overlap);
}

// Viscous coefficient, eqs. (3)-(4): alpha = zeta * 2 sqrt(m* K_N), kg/s, the fraction zeta
// of the critical damping of the pair's relative normal motion. Equal masses (m* = m/2)
// give the paper's zeta sqrt(2 m K_N).
inline double normal_damping_coefficient(double damping, double eff_mass, double k_normal) {
  return 2.0 * damping * std::sqrt(eff_mass * k_normal);
}

// cos and sin of an angle, rad. Below 1e-3 rad (a DEM step's twist is ~1e-6) by their
// Taylor series to phi^4 and phi^5, whose first dropped terms (phi^6/720, phi^7/5040,
// relative) are below 2e-21: the library's values to the last bit or one ulp apart,
// without its call (5 % of a frictional DEM step, 2026-12-18).
inline void small_angle_cos_sin(double phi, double& c, double& s) {
  if (std::abs(phi) < 1e-3) {
    const double p2 = phi * phi;
    c = 1.0 - p2 * (0.5 - p2 * (1.0 / 24.0));
    s = phi * (1.0 - p2 * (1.0 / 6.0 - p2 * (1.0 / 120.0)));
  } else {
    c = std::cos(phi);
    s = std::sin(phi);
  }
}

// Objectivity: carry T with the pair's rigid rotation. First the rotation that takes the
// old normal onto the new one (Rodrigues: R t = c t + k x t + k (k.t) / (1 + c), with
// k = n_old x n_new, c = n_old . n_new; 1/(1 + c) = (1 - c)/|k|^2 without the
// cancellation, and by its series 1/2 + d/4 + d^2/8, d = 1 - c, when d < 1e-5), then the
// twist by `twist_angle` (rad) about the new normal (the mean spin of the two grains
// about n, times dt). Both are exact rotations; T ends in the new tangent plane with |T|
// kept to round-off: the last factor is (1 + eps)^(-1/2) = 1 - eps/2 + 3 eps^2/8 with
// eps = |r|^2/|T|^2 - 1 (round-off after exact rotations, so its error 5 eps^3/16 is nil).
// This keeps square roots and divisions off the contact's dependency chain (1/|T|^2 is
// formed from the stored T, in parallel with the rotation): with the rescaling
// r |T|/|r|, two square roots and a division in series, and the library's sincos, this
// function was 30 % of a frictional DEM step (perf, 2026-12-18). A T far from the new
// plane (|eps| > 1e-6, e.g. a history read from a file) is rescaled exactly.
inline Vec3 rotate_tangential(const Vec3& t, const Vec3& n_old, const Vec3& n_new,
                              double twist_angle) {
  const double tt = t.squaredNorm();
  if (tt == 0.0) return t;
  const double inv_tt = 1.0 / tt;
  const Vec3 k = n_old.cross(n_new);
  const double c = n_old.dot(n_new);
  const double d = 1.0 - c;
  const double inv_1pc = d < 1e-5 ? 0.5 + d * (0.25 + d * 0.125) : 1.0 / (1.0 + c);
  Vec3 r = t * c + k.cross(t) + k * (k.dot(t) * inv_1pc);
  if (twist_angle != 0.0) {
    double ct, st;
    small_angle_cos_sin(twist_angle, ct, st);
    r = r * ct + n_new.cross(r) * st;  // r is (nearly) orthogonal to n_new
  }
  r -= n_new * n_new.dot(r);
  const double rr = r.squaredNorm();
  const double eps = rr * inv_tt - 1.0;
  if (std::abs(eps) <= 1e-6) return r * (1.0 - eps * (0.5 - 0.375 * eps));
  return rr > 0.0 ? Vec3(r * std::sqrt(tt / rr)) : Vec3(Vec3::Zero());
}

// Incremental tangential elasticity with Coulomb projection, eq. (2):
//   T <- T * K_T(h)/K_T(h_old)   if h < h_old (N decreased: no spurious elastic energy),
//   T <- T - K_T(h) du_T          du_T: tangential displacement of j relative to i, m,
//   T <- T * mu N / |T|          if |T| > mu N (N: elastic normal force only).
// K_T = alpha_T K_N. Returns true when the contact slides (projection applied). The
// Coulomb test compares squares: only a sliding contact pays the square root.
inline bool update_tangential_force(Vec3& t, double kt_old, double kt_new, const Vec3& du_t,
                                    double coulomb_limit) {
  if (kt_new < kt_old) t *= (kt_old > 0.0 ? kt_new / kt_old : 0.0);
  t -= kt_new * du_t;
  const double tt = t.squaredNorm();
  if (tt > coulomb_limit * coulomb_limit) {
    t *= coulomb_limit / std::sqrt(tt);
    return true;
  }
  return false;
}

// Everything one contact needs for a step.
struct ContactKinematics {
  Vec3 normal;          // unit, i -> j
  double overlap;       // h, m
  Vec3 rel_velocity;    // velocity of j's contact point minus i's, m/s
  double twist_rate;    // mean spin of the pair about the normal, rad/s
};

struct ContactResponse {
  double normal_elastic = 0.0;  // N, elastic part (>= 0), N
  double normal_viscous = 0.0;  // N^v = alpha hdot, N
  Vec3 force = Vec3::Zero();    // total force on j by i: (N + N^v) n + T, N
  double k_normal = 0.0;        // K_N, N/m
  bool sliding = false;
};

// One time step dt of a touching pair (h > 0): updates the history (tangential force,
// normal, overlap) in place and returns the force. With mu = 0 the tangential part is
// skipped entirely (a scene pays only for the physics it uses).
inline ContactResponse hertz_mindlin_step(const PairParams& p, const ContactKinematics& k,
                                          double dt, Vec3& t, Vec3& n_old, double& h_old) {
  ContactResponse out;
  out.normal_elastic = hertz_normal_force(p.modulus, p.eff_radius, k.overlap);
  out.k_normal = hertz_normal_stiffness(p.modulus, p.eff_radius, k.overlap);
  const double vn = k.rel_velocity.dot(k.normal);  // > 0 when separating
  out.normal_viscous =
      -normal_damping_coefficient(p.damping, p.eff_mass, out.k_normal) * vn;  // hdot = -vn
  out.force = (out.normal_elastic + out.normal_viscous) * k.normal;
  if (p.friction > 0.0) {
    if (h_old > 0.0) {
      t = rotate_tangential(t, n_old, k.normal, k.twist_rate * dt);
    } else {
      t.setZero();  // a new contact starts with no tangential force
    }
    const double kt_new = p.tangential_ratio * out.k_normal;
    // K_T(h_old) matters only when unloading: K_T is monotone in h also in rounded
    // arithmetic, so kt_new < kt_old implies h < h_old (the square root saved otherwise).
    const double kt_old = k.overlap < h_old
                              ? p.tangential_ratio * hertz_normal_stiffness(p.modulus, p.eff_radius, h_old)
                              : kt_new;
    const Vec3 du_t = (k.rel_velocity - vn * k.normal) * dt;
    out.sliding = update_tangential_force(t, kt_old, kt_new, du_t, p.friction * out.normal_elastic);
    out.force += t;
  } else {
    t.setZero();
  }
  n_old = k.normal;
  h_old = k.overlap;
  return out;
}

}  // namespace granpack
