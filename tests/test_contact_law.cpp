// The Hertz-Mindlin law of paper section II.A against closed forms.
#include <doctest/doctest.h>

#include <cfloat>
#include <cmath>
#include <cstdint>

#include <Eigen/Geometry>

#include "approx.hpp"
#include "contact/contact_linearization.hpp"
#include "contact/hertz_mindlin.hpp"

using namespace granpack;
using granpack::test::rel;

namespace {
Material glass() { return Material{}; }
}  // namespace

TEST_CASE("contact: two-sphere Hertz force and stiffness match eq. (1)") {
  const Material m = glass();
  const double a = 1e-3, Et = m.effective_modulus();
  const PairParams p = PairParams::make(m, a / 2, a / 2, 1.0, 1.0);
  CHECK(p.eff_radius == rel(a / 4, 1e-12));
  for (double h : {1e-9, 1e-7, 1e-5}) {
    const double expected = Et * std::sqrt(a) / 3.0 * std::pow(h, 1.5);  // eq. (1)
    CHECK(hertz_normal_force(p.modulus, p.eff_radius, h) == rel(expected, 1e-13));
    // K_N = dN/dh by central differences.
    const double dh = 1e-4 * h;
    const double fd = (hertz_normal_force(p.modulus, p.eff_radius, h + dh) -
                       hertz_normal_force(p.modulus, p.eff_radius, h - dh)) / (2 * dh);
    CHECK(hertz_normal_stiffness(p.modulus, p.eff_radius, h) == rel(fd, 1e-7));
  }
  CHECK(hertz_normal_force(p.modulus, p.eff_radius, -1e-6) == 0.0);
  CHECK(m.tangential_ratio() == rel((2 - 0.6) / (2 - 0.3), 1e-12));
}

TEST_CASE("contact: damping coefficient is zeta sqrt(2 m K_N) for equal beads, eq. (4)") {
  const double mass = 2.0, kn = 3.0e5, zeta = 0.98;
  CHECK(normal_damping_coefficient(zeta, mass / 2, kn) == rel(zeta * std::sqrt(2 * mass * kn), 1e-12));
}

TEST_CASE("contact: tangential force saturates at exactly mu N (Coulomb)") {
  const double kt = 1e5, mu = 0.3, N = 2.0;
  Vec3 t = Vec3::Zero();
  const Vec3 du(1e-7, 2e-7, 0);
  bool slid = false;
  int steps_elastic = 0;
  for (int s = 0; s < 200; ++s) {
    slid = update_tangential_force(t, kt, kt, du, mu * N);
    if (!slid) {
      ++steps_elastic;
      CHECK(t.norm() == rel(kt * du.norm() * steps_elastic, 1e-12));
    }
    CHECK(t.norm() <= mu * N * (1 + 1e-15));
  }
  CHECK(slid);
  CHECK(t.norm() == rel(mu * N, 1e-15));
  CHECK(t.normalized().dot(-du.normalized()) == rel(1.0, 1e-12));  // opposes sliding
  // Reversing the motion unloads elastically at once.
  update_tangential_force(t, kt, kt, -du, mu * N);
  CHECK(t.norm() == rel(mu * N - kt * du.norm(), 1e-12));
}

TEST_CASE("contact: T scales with K_T when N decreases, and only then") {
  Vec3 t(0.1, 0, 0);
  const double kt_old = 4.0, kt_new = 1.0;
  update_tangential_force(t, kt_old, kt_new, Vec3::Zero(), 10.0);
  CHECK(t.x() == rel(0.025, 1e-12));
  update_tangential_force(t, kt_new, kt_old, Vec3::Zero(), 10.0);  // reloading: unchanged
  CHECK(t.x() == rel(0.025, 1e-12));
  // Through the full step: halving h scales T by sqrt(1/2) (K_T ~ h^1/2).
  const Material m = glass();
  const PairParams p = PairParams::make(m, 5e-4, 5e-4, 1e-6, 1e-6);
  Vec3 tf(1e-3, 0, 0), n(0, 0, 1);
  double h = 2e-7;
  ContactKinematics k{Vec3(0, 0, 1), 1e-7, Vec3::Zero(), 0.0};
  hertz_mindlin_step(p, k, 1e-8, tf, n, h);
  CHECK(tf.norm() == rel(1e-3 * std::sqrt(0.5), 1e-12));
}

TEST_CASE("contact: |T| unchanged and carried along under a rigid rotation of the pair") {
  const Material m = glass();
  const PairParams p = PairParams::make(m, 5e-4, 5e-4, 1e-6, 1e-6);
  // Pair along x, rotating rigidly about an oblique axis: no relative velocity at the
  // contact point, so T must only turn with the pair.
  const Vec3 omega = Vec3(0.3, -0.5, 2.0) * 100.0;  // rad/s
  const double h = 1e-6, d = 1e-3 - h, dt = 1e-6;
  Vec3 r(d, 0, 0);
  Vec3 t(0, 2e-3, 1e-3), n = r.normalized();
  double h_old = h;
  const double t0 = t.norm();
  Vec3 t_expected = t;
  for (int s = 0; s < 2000; ++s) {
    const Eigen::AngleAxisd rot(omega.norm() * dt, omega.normalized());
    r = rot * r;
    t_expected = rot * t_expected;
    const Vec3 nn = r.normalized();
    // Rigid motion: u_b - u_a = omega x r and both spins = omega; arms R - h/2 sum to d.
    const double arm = 5e-4 - h / 2;
    ContactKinematics k{nn, h, omega.cross(r) - (2 * arm * omega).cross(nn), omega.dot(nn)};
    CHECK(k.rel_velocity.norm() < 1e-12);
    hertz_mindlin_step(p, k, dt, t, n, h_old);
  }
  // Only the round-off of the rigid-body relative velocity (~1e-12 m/s) feeds T: far below
  // the 1e-6 a spurious arm error of h/a would give.
  CHECK(t.norm() == rel(t0, 1e-7));
  CHECK(std::abs(t.dot(r.normalized())) < 1e-15);
  CHECK((t - t_expected).norm() < 1e-3 * t0);  // follows the rotation to O(dt)
}

TEST_CASE("contact: the rotation of T alone preserves |T| to round-off") {
  const Vec3 n_old = Vec3(1, 2, 3).normalized(), n_new = Vec3(1.1, 1.9, 3.05).normalized();
  Vec3 t = Vec3(3, 0, -1);
  t -= n_old * n_old.dot(t);
  const Vec3 r = rotate_tangential(t, n_old, n_new, 0.37);
  CHECK(r.norm() == rel(t.norm(), 1e-15));
  CHECK(std::abs(r.dot(n_new)) < 1e-15 * t.norm());
}

TEST_CASE("contact: the rotation of T follows the exact rotation of the normal, also for tiny turns") {
  // The normal turned by angle phi about an axis e in the tangent plane: T (also in the
  // plane) must turn with it, R t = t cos(phi) + (e x t) sin(phi) + e (e.t)(1 - cos(phi)).
  const Vec3 n_old = Vec3(1, 2, 3).normalized();
  const Vec3 e = n_old.cross(Vec3(0, 0, 1)).normalized();
  Vec3 t = Vec3(3, 0, -1);
  t -= n_old * n_old.dot(t);
  for (double phi : {1e-9, 3e-6, 1e-3, 0.2}) {
    CAPTURE(phi);
    const Vec3 n_new = n_old * std::cos(phi) + e.cross(n_old) * std::sin(phi);
    const Vec3 expected = t * std::cos(phi) + e.cross(t) * std::sin(phi) + e * (e.dot(t) * (1.0 - std::cos(phi)));
    const Vec3 r = rotate_tangential(t, n_old, n_new, 0.0);
    CHECK((r - expected).norm() < 4e-16 * t.norm() * std::max(1.0, phi / 1e-3));
  }
}

TEST_CASE("contact: small_angle_cos_sin is the library's cos and sin to an ulp") {
  auto ulps = [](double a, double b) {
    return std::abs(a - b) / (std::nextafter(std::abs(b), INFINITY) - std::abs(b));
  };
  std::uint64_t state = 7;
  double worst_c = 0.0, worst_s = 0.0;
  for (int k = 0; k < 200000; ++k) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    const double u = static_cast<double>(state >> 11) * 0x1.0p-53;  // [0, 1)
    // log-uniform magnitudes from 1e-12 to 1e-2 rad, both signs: the series below 1e-3
    const double phi = (k % 2 ? 1.0 : -1.0) * std::pow(10.0, -12.0 + 10.0 * u);
    double c, s;
    small_angle_cos_sin(phi, c, s);
    worst_c = std::max(worst_c, ulps(c, std::cos(phi)));
    worst_s = std::max(worst_s, ulps(s, std::sin(phi)));
  }
  CAPTURE(worst_c);
  CAPTURE(worst_s);
  CHECK(worst_c <= 1.0);
  CHECK(worst_s <= 1.0);
}

TEST_CASE("contact: the twist of T is the exact rotation about the new normal") {
  // No change of the normal; T turns by the twist angle about n, with |T| kept, for a
  // DEM step's tiny twists (series) and a large one (the library's cos and sin).
  const Vec3 n = Vec3(1, -2, 2).normalized();
  Vec3 t = Vec3(0.3, 1.0, -0.2);
  t -= n * n.dot(t);
  for (double phi : {1e-9, 2e-6, 5e-4, 0.3, -0.7}) {
    CAPTURE(phi);
    const Vec3 expected = Eigen::AngleAxisd(phi, n) * t;
    const Vec3 r = rotate_tangential(t, n, n, phi);
    CHECK((r - expected).norm() < 4e-16 * t.norm());
    CHECK(r.norm() == rel(t.norm(), 1e-15));
  }
}

TEST_CASE("contact: a T off the tangent plane is put into the new plane with |T| kept") {
  // A history read from a file may carry a T with a normal component (eps > 1e-6 in
  // rotate_tangential: the exact rescaling, not its series).
  const Vec3 n_old = Vec3(0, 0, 1), n_new = Vec3(0.01, 0, 1).normalized();
  const Vec3 t = Vec3(1.0, 0.5, 0.2);
  const Vec3 r = rotate_tangential(t, n_old, n_new, 1e-6);
  CHECK(std::abs(r.dot(n_new)) < 1e-15 * t.norm());
  CHECK(r.norm() == rel(t.norm(), 1e-15));
  // T along the new normal has no tangential part left: zero, not NaN.
  CHECK(rotate_tangential(Vec3(0, 0, 2.0), n_old, n_old, 0.0).norm() == 0.0);
}

namespace {

// One contact taken through one increment in the two forms of the law: the DEM's step
// (hertz_mindlin_step over one dt, relative velocity = displacement / dt, spins = rotations
// / dt, as DemSolver assembles them) and Newton's (evaluate_contact, return mapping on).
// Both start from the history (T0, n0, h0) at branch r0 and end at branch r with grain
// rotations theta_i, theta_j.
struct TwoForms {
  Vec3 t_dem, t_newton;
  bool sliding_dem = false, sliding_newton = false;
  double normal_dem = 0.0, normal_newton = 0.0;
  Vec3 moment_i_dem, moment_i_newton, moment_j_dem, moment_j_newton;
};

constexpr double kR = 0.5e-3;  // both radii, m

TwoForms one_increment(const PairParams& law, const Vec3& t0, const Vec3& n0, const Vec3& r0,
                       const Vec3& r, const Vec3& theta_i, const Vec3& theta_j) {
  const double h0 = 2 * kR - r0.norm();
  TwoForms out;
  {
    const double dt = 1e-6;  // s; any value: velocities are displacements / dt
    const double d = r.norm();
    ContactKinematics kin;
    kin.normal = r / d;
    kin.overlap = 2 * kR - d;
    const double arm = contact_arm(kR, kin.overlap);
    kin.rel_velocity = (r - r0) / dt + contact_point_spin_motion(arm, theta_i / dt, arm,
                                                                 theta_j / dt, kin.normal);
    kin.twist_rate = twist_about_normal(theta_i / dt, theta_j / dt, kin.normal);
    Vec3 t = t0, n_old = n0;
    double h_old = h0;
    const ContactResponse c = hertz_mindlin_step(law, kin, dt, t, n_old, h_old);
    out.t_dem = t;
    out.sliding_dem = c.sliding;
    out.normal_dem = c.normal_elastic;
    const ContactMoments m = contact_moments(kin.normal, t, arm, arm);
    out.moment_i_dem = m.i;
    out.moment_j_dem = m.j;
  }
  IncrementStart st;
  st.t0 = t0;
  st.n0 = n0;
  st.h0 = h0;
  st.r0 = r0;
  const ContactState cs =
      evaluate_contact(law, kR, kR, r, theta_i, theta_j, st, StatusRule::ReturnMapping, nullptr);
  out.t_newton = cs.tangential;
  out.sliding_newton = cs.sliding;
  out.normal_newton = cs.normal_force;
  out.moment_i_newton = cs.moment_i;
  out.moment_j_newton = cs.moment_j;
  return out;
}

// An orthonormal pair (e1, e2) of the plane normal to n.
void tangent_basis(const Vec3& n, Vec3& e1, Vec3& e2) {
  e1 = n.cross(Vec3(0, 0, 1)).normalized();
  e2 = n.cross(e1);
}

}  // namespace

TEST_CASE("contact: one increment in the DEM form and in Newton's form gives the same T to round-off") {
  // No rotation of the normal and no twist (r moves along n0; the grains roll about axes
  // in the tangent plane): Newton's first-order transport P_n (T0 + w_t n0 x T0) is then
  // the DEM's exact rotation, and the two forms must agree to round-off in every branch of
  // eq. (2): loading and unloading (T0 scaled by K_T(h)/K_T(h0)), stick and slip (Coulomb
  // return onto |T| = mu N). Tolerance: the tangential displacement is a difference of
  // vectors of length ~R_i + R_j (Newton: -P_n r0; DEM: P_n (r - r0)), so each form knows
  // K_T du_T to ~K_T eps (R_i + R_j), and T0's transport to ~eps |T0|: 16 eps (|T0| +
  // K_T (R_i + R_j)), ~1e-12 N here against T ~ 1e-2 N. A wrong arm (R instead of R - h/2)
  // would differ by K_T theta h/2 ~ 1e-6 N, a wrong unloading scale by ~1e-3 N.
  const Material m = glass();
  const PairParams law = PairParams::make(m, kR, kR, 1.3e-6, 1.3e-6);
  const Vec3 n0 = Vec3(0.3, -0.5, 0.8).normalized();
  Vec3 e1, e2;
  tangent_basis(n0, e1, e2);
  const double h0 = 2e-7;
  const Vec3 r0 = (2 * kR - h0) * n0;
  const double limit0 = law.friction * hertz_normal_force(law.modulus, law.eff_radius, h0);
  const Vec3 t0 = 0.6 * limit0 * (0.8 * e1 + 0.6 * e2);
  struct Case {
    const char* name;
    double h;          // overlap at the end, m
    double rotation;   // rolling angle of each grain, rad
    bool slides;
  };
  for (const Case& k : {Case{"loading, stick", 2.2e-7, 2e-7, false},
                        Case{"unloading, stick", 1.5e-7, 2e-7, false},
                        Case{"loading, slip", 2.1e-7, 2e-4, true},
                        Case{"unloading, slip", 1.2e-7, 2e-4, true}}) {
    CAPTURE(k.name);
    const Vec3 r = (2 * kR - k.h) * n0;
    const Vec3 theta_i = k.rotation * e1, theta_j = -0.4 * k.rotation * e1 + 0.7 * k.rotation * e2;
    const TwoForms f = one_increment(law, t0, n0, r0, r, theta_i, theta_j);
    const double kt = law.tangential_ratio * hertz_normal_stiffness(law.modulus, law.eff_radius, k.h);
    const double tol = 16 * DBL_EPSILON * (t0.norm() + kt * 2 * kR);
    CAPTURE(f.t_dem.transpose());
    CAPTURE(f.t_newton.transpose());
    CHECK(f.sliding_dem == k.slides);
    CHECK(f.sliding_newton == k.slides);
    CHECK(f.normal_dem == f.normal_newton);  // the same kernel on the same h
    CHECK((f.t_dem - f.t_newton).norm() < tol);
    CHECK((f.t_dem - t0).norm() > 1e4 * tol);  // the increment changed T
    const double arm = contact_arm(kR, k.h);
    CHECK((f.moment_i_dem - f.moment_i_newton).norm() < arm * tol);
    CHECK((f.moment_j_dem - f.moment_j_newton).norm() < arm * tol);
    if (k.slides) CHECK(f.t_dem.norm() == rel(law.friction * f.normal_dem, 1e-14));
  }
}

TEST_CASE("contact: with a turning normal and a twist the two forms differ at second order only") {
  // Newton linearises the transport of T0 (projection onto the new tangent plane, twist to
  // first order): its T must differ from the DEM's exact rotation by O(lambda^2) for an
  // increment scaled by lambda: the pair turned rigidly by omega ~ 1.5e-3 lambda rad (the
  // normal turns, and the grains' common rotation omega . n0 twists T), plus some rolling
  // (a stick increment of T) and an overlap change. The gap must fall 4x per halving of
  // lambda, and be ~|omega|^2 |T0|.
  const Material m = glass();
  const PairParams law = PairParams::make(m, kR, kR, 1.3e-6, 1.3e-6);
  const Vec3 n0 = Vec3(-0.2, 0.7, 0.4).normalized();
  Vec3 e1, e2;
  tangent_basis(n0, e1, e2);
  const double h0 = 2e-7;
  const Vec3 r0 = (2 * kR - h0) * n0;
  const double limit0 = law.friction * hertz_normal_force(law.modulus, law.eff_radius, h0);
  const Vec3 t0 = 0.5 * limit0 * (0.6 * e1 - 0.8 * e2);
  auto gap = [&](double lambda) {
    const Vec3 omega = 1e-3 * lambda * (e1 + 0.5 * e2 + n0);
    const Vec3 n = Eigen::AngleAxisd(omega.norm(), omega.normalized()) * n0;
    const Vec3 r = (2 * kR - h0 * (1.0 + 0.1 * lambda)) * n;
    const Vec3 theta_i = omega + 1e-7 * lambda * e2;
    const Vec3 theta_j = omega - 2e-7 * lambda * e1;
    const TwoForms f = one_increment(law, t0, n0, r0, r, theta_i, theta_j);
    CHECK(!f.sliding_dem);
    CHECK(!f.sliding_newton);
    CHECK((f.t_dem - t0).norm() > 1e-3 * lambda * t0.norm());  // T turned and grew
    return (f.t_dem - f.t_newton).norm();
  };
  const double g1 = gap(1.0), g2 = gap(0.5), g4 = gap(0.25);
  CAPTURE(g1);
  CAPTURE(g2);
  CAPTURE(g4);
  CHECK(g1 < 1e-5 * t0.norm());  // |omega|^2 = 2.25e-6, times |T0| and a factor of order 1
  CHECK(g1 / g2 == doctest::Approx(4.0).epsilon(0.1));
  CHECK(g2 / g4 == doctest::Approx(4.0).epsilon(0.1));
}
