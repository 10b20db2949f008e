#pragma once
// The contact law of paper section II.A as pure functions (STYLE.md 1, 2, 16): geometry and
// history in, force (and stiffness) out. The DEM step (hertz_mindlin_step below), the static
// force evaluation (static_forces.cpp) and Newton's linearisation (contact_linearization.cpp)
// all call these kernels, so they cannot drift apart; tests/test_contact_law.cpp takes one
// contact through the same increment in the DEM form and in Newton's.
//
// Conventions: the normal n points from grain i to grain j; forces are those exerted by
// i on j (positive normal force = repulsive); h > 0 is the overlap (deflection).
#include <algorithm>
#include <cmath>

#include "model/material.hpp"
#include "model/vec.hpp"

namespace granpack {

// R* = R_i R_j / (R_i + R_j), m (a/4 for equal spheres of diameter a).
inline double effective_radius(double ri, double rj) { return ri * rj / (ri + rj); }
// m* = m_i m_j / (m_i + m_j), kg (m/2 for equal masses).
inline double effective_mass(double mi, double mj) { return mi * mj / (mi + mj); }

// The law's constants of one pair: the material's, R* and m* of the two grains. The one
// parameter struct of the law (DEM and Newton); how Newton's statuses are chosen is an
// argument of evaluate_contact, not a constant of the pair.
struct PairParams {
  double modulus = 0.0;         // E~ = E/(1-nu^2), Pa
  double eff_radius = 0.0;      // R*, m
  double eff_mass = 0.0;        // m*, kg (DEM damping only)
  double tangential_ratio = 0;  // alpha_T = K_T/K_N, eq. (2)
  double friction = 0.0;        // mu; 0 skips the tangential part entirely
  double damping = 0.0;         // zeta (DEM only)

  // The material's constants; R* and m* are left for the caller to set per pair.
  static PairParams of_material(const Material& mat) {
    PairParams p;
    p.modulus = mat.effective_modulus();
    p.tangential_ratio = mat.tangential_ratio();
    p.friction = mat.friction;
    p.damping = mat.damping;
    return p;
  }
  static PairParams make(const Material& mat, double ri, double rj, double mi, double mj) {
    PairParams p = of_material(mat);
    p.eff_radius = effective_radius(ri, rj);
    p.eff_mass = effective_mass(mi, mj);
    return p;
  }
};

// The overlap that the normal law sees: h, or 0 for h <= 0 (apart; then N = K_N = 0 by the
// formulas themselves). A select, not a branch around the square root, so that a loop of
// these kernels vectorises (the DEM's normal_pass); NaN stays NaN.
inline double positive_overlap(double overlap) { return overlap <= 0.0 ? 0.0 : overlap; }

// Hertz, eq. (1): N = (2/3) E~ sqrt(R*) h^(3/2), N. For equal spheres of diameter a,
// R* = a/4 and this is N = E~ sqrt(a)/3 h^(3/2).
inline double hertz_normal_force(double modulus, double eff_radius, double overlap) {
  const double h = positive_overlap(overlap);
  return (2.0 / 3.0) * modulus * std::sqrt(eff_radius * h) * h;
}

// K_N = dN/dh = E~ sqrt(R* h), N/m.
inline double hertz_normal_stiffness(double modulus, double eff_radius, double overlap) {
  return modulus * std::sqrt(eff_radius * positive_overlap(overlap));
}

// Viscous coefficient, eqs. (3)-(4): alpha = zeta * 2 sqrt(m* K_N), kg/s, the fraction zeta
// of the critical damping of the pair's relative normal motion. Equal masses (m* = m/2)
// give the paper's zeta sqrt(2 m K_N).
inline double normal_damping_coefficient(double damping, double eff_mass, double k_normal) {
  return 2.0 * damping * std::sqrt(eff_mass * k_normal);
}

// Unloading scale of T, eq. (2): K_T(h)/K_T(h0), given the two stiffnesses (= sqrt(h/h0)
// for Hertz, K_T = alpha_T K_N ~ h^1/2). When N decreases (h < h0) T is scaled by it, so
// that unloading releases no spurious elastic energy. 0 when K_T(h0) = 0.
inline double unloading_scale(double kt_new, double kt_old) {
  return kt_old > 0.0 ? kt_new / kt_old : 0.0;
}

// The same scale for the Hertz law in terms of the overlaps: K_T(h)/K_T(h0) = sqrt(h/h0)
// (K_T ~ h^(1/2), eq. (2)). Newton's linearisation uses this form, whose derivative
// ds/dh = s/(2h) it needs; it equals unloading_scale of the two stiffnesses to an ulp or
// two, and each caller keeps its own form so that neither's results change by that ulp.
inline double hertz_unloading_scale(double overlap, double overlap_old) {
  return std::sqrt(overlap / overlap_old);
}

// Elastic trial of eq. (2): T_tr = s T - K_T du_T, N, with s the unloading scale (1 when
// loading) and du_T the tangential displacement of j's contact point relative to i's, m.
inline Vec3 elastic_trial(const Vec3& t, double scale, double kt, const Vec3& du_t) {
  return scale * t - kt * du_t;
}

// Coulomb test, on squares (only a sliding contact pays a square root): |T|^2 > (mu N)^2,
// with N the elastic normal force only.
inline bool exceeds_coulomb_limit(double t_squared_norm, double coulomb_limit) {
  return t_squared_norm > coulomb_limit * coulomb_limit;
}

// Coulomb return: T projected onto the circle |T| = mu N, T mu N / |T| (t_norm = |T|;
// zero when T is).
inline Vec3 coulomb_projection(const Vec3& t, double t_norm, double coulomb_limit) {
  return t_norm > 0.0 ? Vec3(t * (coulomb_limit / t_norm)) : Vec3(Vec3::Zero());
}

// The part of v in the plane normal to the unit n: (I - n n^T) v.
inline Vec3 tangential_part(const Vec3& v, const Vec3& n) { return v - n * n.dot(v); }

// Twist rate (or angle) of the pair about its normal: the mean spin (w_i + w_j) . n / 2,
// rad/s from angular velocities (DEM), rad from rotations (Newton).
inline double twist_about_normal(const Vec3& spin_i, const Vec3& spin_j, const Vec3& n) {
  return 0.5 * (spin_i + spin_j).dot(n);
}

// A tangent vector t turned about the unit normal n by the angle whose cosine and sine are
// c and s: t c + (n x t) s (exact for t normal to n; Newton's first-order twist is c = 1,
// s = angle).
inline Vec3 twist_tangential(const Vec3& t, const Vec3& n, double c, double s) {
  return t * c + n.cross(t) * s;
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

// Objectivity: carry T with the pair's rigid rotation (the DEM's exact transport). First
// the rotation that takes the old normal onto the new one (Rodrigues: R t = c t + k x t +
// k (k.t) / (1 + c), with k = n_old x n_new, c = n_old . n_new; 1/(1 + c) = (1 - c)/|k|^2
// without the cancellation, and by its series 1/2 + d/4 + d^2/8, d = 1 - c, when d < 1e-5),
// then the twist by `twist_angle` (rad) about the new normal (the mean spin of the two
// grains about n, times dt). Both are exact rotations; T ends in the new tangent plane with
// |T| kept to round-off: the last factor is (1 + eps)^(-1/2) = 1 - eps/2 + 3 eps^2/8 with
// eps = |r|^2/|T|^2 - 1 (round-off after exact rotations, so its error 5 eps^3/16 is nil).
// This keeps square roots and divisions off the contact's dependency chain (1/|T|^2 is
// formed from the stored T, in parallel with the rotation): with the rescaling
// r |T|/|r|, two square roots and a division in series, and the library's sincos, this
// function was 30 % of a frictional DEM step (perf, 2026-12-18). A T far from the new
// plane (|eps| > 1e-6, e.g. a history read from a file) is rescaled exactly. The twist and
// the projection are the formulas of twist_tangential and tangential_part written in place:
// through the two calls GCC 12 scheduled this function 1.25x slower (perf, n = 4000).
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
    r = r * ct + n_new.cross(r) * st;  // twist_tangential, r (nearly) orthogonal to n_new
  }
  r -= n_new * n_new.dot(r);  // tangential_part, in place
  const double rr = r.squaredNorm();
  const double eps = rr * inv_tt - 1.0;
  if (std::abs(eps) <= 1e-6) return r * (1.0 - eps * (0.5 - 0.375 * eps));
  return rr > 0.0 ? Vec3(r * std::sqrt(tt / rr)) : Vec3(Vec3::Zero());
}

// The same transport to first order in the rotation (Newton's increment, whose
// derivatives need it smooth and simple): the twist by `twist_angle` about n_old to first
// order, then the projection onto the new tangent plane, P_n (T + w (n_old x T)). It
// differs from rotate_tangential by O(angle^2) |T|.
inline Vec3 transport_tangential_linear(const Vec3& t, const Vec3& n_old, const Vec3& n_new,
                                        double twist_angle) {
  return tangential_part(twist_tangential(t, n_old, 1.0, twist_angle), n_new);
}

// Incremental tangential elasticity with Coulomb projection, eq. (2):
//   T <- T * K_T(h)/K_T(h_old)   if h < h_old (N decreased: no spurious elastic energy),
//   T <- T - K_T(h) du_T          du_T: tangential displacement of j relative to i, m,
//   T <- T * mu N / |T|          if |T| > mu N (N: elastic normal force only).
// K_T = alpha_T K_N. Returns true when the contact slides (projection applied).
inline bool update_tangential_force(Vec3& t, double kt_old, double kt_new, const Vec3& du_t,
                                    double coulomb_limit) {
  if (kt_new < kt_old) t *= unloading_scale(kt_new, kt_old);
  t -= kt_new * du_t;
  const double tt = t.squaredNorm();
  if (!exceeds_coulomb_limit(tt, coulomb_limit)) return false;
  t = coulomb_projection(t, std::sqrt(tt), coulomb_limit);
  return true;
}

// Contact arm: the contact point sits at a_i = R_i - h/2 from grain i's centre along n
// (and a_j = R_j - h/2 from j's along -n), m. The arms add up to d = |r|, so a rigid
// motion of the pair moves the two contact points alike (objectivity).
inline double contact_arm(double radius, double overlap) { return radius - 0.5 * overlap; }

// Motion of j's contact point relative to i's from the grains' spins: -(a_i w_i + a_j w_j)
// x n, m/s from angular velocities (DEM), m from rotations (Newton).
inline Vec3 contact_point_spin_motion(double arm_i, const Vec3& spin_i, double arm_j,
                                      const Vec3& spin_j, const Vec3& n) {
  return -(arm_i * spin_i + arm_j * spin_j).cross(n);
}

// Moments of one contact's force on its grains, N m: -F at a_i n on i and F at -a_j n on
// j give M_i = -a_i n x T and M_j = -a_j n x T (the normal part has no arm).
struct ContactMoments {
  Vec3 i, j;
};
inline ContactMoments contact_moments(const Vec3& n, const Vec3& t, double arm_i,
                                      double arm_j) {
  const Vec3 nxt = n.cross(t);
  return {-arm_i * nxt, -arm_j * nxt};
}

// Force on j by i: F = N n + T, N.
inline Vec3 contact_force(double normal_force, const Vec3& n, const Vec3& t) {
  return normal_force * n + t;
}

// One contact's share of the stress, eq. (5): F r^T (F on j, r = x_j - x_i the branch
// vector), N m; sigma = (1/Omega) [sum_k m_k u_k u_k^T + sum_c F_c r_c^T].
inline Mat3 stress_share(const Vec3& force, const Vec3& branch) {
  return force * branch.transpose();
}

// s += stress_share(force, branch), column by column: the same products and sums, so the
// same bits, without the 3x3 temporary (which the DEM's pair loop stored and read back
// across a stack slot at every contact: two failed store forwards per contact, perf).
inline void add_stress_share(Mat3& s, const Vec3& force, const Vec3& branch) {
  for (int b = 0; b < 3; ++b) s.col(b) += force * branch[b];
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

// The normal law of one pair at overlap h: N (eq. (1)), N; K_N, N/m; the viscous
// coefficient alpha (eqs. (3)-(4)), kg/s. Scalars only, so that a loop over contacts held
// in arrays (the DEM's) can evaluate it for several contacts at once.
struct NormalLaw {
  double force, stiffness, damping;
};
inline NormalLaw normal_law(double modulus, double damping, double eff_radius, double eff_mass,
                            double overlap) {
  const double k_normal = hertz_normal_stiffness(modulus, eff_radius, overlap);
  return {hertz_normal_force(modulus, eff_radius, overlap), k_normal,
          normal_damping_coefficient(damping, eff_mass, k_normal)};
}

// The tangential part of one time step dt of a touching pair (h > 0), eq. (2): T of the
// last step (normal n_old, overlap h_old; h_old <= 0 for a new contact, which starts with
// T = 0) carried with the pair's rotation and twist, then unloaded, loaded by K_T du_T and
// projected onto the Coulomb circle. k_normal: K_N at k.overlap, N/m; normal_force: the
// elastic N, N; vn = v . n, m/s (> 0 when separating). Returns T now, N; `sliding` tells
// whether the Coulomb projection applied. lib/contact/tangential_pass.cpp evaluates the
// same formulas over arrays of contacts, and this function for its rare contacts.
inline Vec3 tangential_step(const PairParams& p, const ContactKinematics& k, double k_normal,
                            double normal_force, double vn, double dt, const Vec3& t_old,
                            const Vec3& n_old, double h_old, bool& sliding) {
  Vec3 t = h_old > 0.0 ? rotate_tangential(t_old, n_old, k.normal, k.twist_rate * dt)
                       : Vec3(Vec3::Zero());  // a new contact starts with no tangential force
  const double kt_new = p.tangential_ratio * k_normal;
  // K_T(h_old) matters only when unloading: K_T is monotone in h also in rounded
  // arithmetic, so kt_new < kt_old implies h < h_old (the square root saved otherwise).
  const double kt_old = k.overlap < h_old
                            ? p.tangential_ratio * hertz_normal_stiffness(p.modulus, p.eff_radius, h_old)
                            : kt_new;
  const Vec3 du_t = (k.rel_velocity - vn * k.normal) * dt;
  sliding = update_tangential_force(t, kt_old, kt_new, du_t, p.friction * normal_force);
  return t;
}

// One time step dt of a touching pair (h > 0) whose normal law `nl` at k.overlap is known:
// updates the history (tangential force, normal, overlap) in place and returns the force.
// With mu = 0 the tangential part is skipped entirely (a scene pays only for the physics it
// uses).
inline ContactResponse hertz_mindlin_step(const PairParams& p, const ContactKinematics& k,
                                          const NormalLaw& nl, double dt, Vec3& t, Vec3& n_old,
                                          double& h_old) {
  ContactResponse out;
  out.normal_elastic = nl.force;
  out.k_normal = nl.stiffness;
  const double vn = k.rel_velocity.dot(k.normal);  // > 0 when separating
  out.normal_viscous = -nl.damping * vn;           // hdot = -vn
  out.force = (out.normal_elastic + out.normal_viscous) * k.normal;
  if (p.friction > 0.0) {
    t = tangential_step(p, k, out.k_normal, out.normal_elastic, vn, dt, t, n_old, h_old,
                        out.sliding);
    out.force += t;
  } else {
    t.setZero();
  }
  n_old = k.normal;
  h_old = k.overlap;
  return out;
}

// The same with the normal law evaluated here.
inline ContactResponse hertz_mindlin_step(const PairParams& p, const ContactKinematics& k,
                                          double dt, Vec3& t, Vec3& n_old, double& h_old) {
  const NormalLaw nl = normal_law(p.modulus, p.damping, p.eff_radius, p.eff_mass, k.overlap);
  return hertz_mindlin_step(p, k, nl, dt, t, n_old, h_old);
}

}  // namespace granpack
