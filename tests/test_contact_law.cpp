// The Hertz-Mindlin law of paper section II.A against closed forms.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>

#include <Eigen/Geometry>

#include "approx.hpp"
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
