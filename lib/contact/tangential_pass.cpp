#include "contact/tangential_pass.hpp"

#include <cmath>

namespace granpack {

namespace {

// Each loop below is compiled twice, for SSE2 (x86-64's baseline: 2 contacts per
// instruction) and AVX2 (4), the one the processor runs chosen at load time. Lanes are
// independent (no sum across contacts) and no fma is formed (-ffp-contract=off), so both
// give the same bits.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define GRANPACK_WIDE_LOOP __attribute__((target_clones("avx2", "default")))
#else
#define GRANPACK_WIDE_LOOP
#endif

// rotate_tangential (hertz_mindlin.hpp) for every contact with h_old > 0, T = 0 for the
// others, without a branch: both sides of each of its tests are evaluated and one is
// selected (the twist by small_angle_cos_sin's series; a zero twist then gives r * 1 +
// (n x r) * 0, rotate_tangential's r). Contacts whose twist is 1e-3 rad or more, or whose
// rotated T is off by more than 1e-6 in |T|^2 (the cases rotate_tangential treats with
// another formula), get redo = 1.
GRANPACK_WIDE_LOOP void transport_pass(double dt, const TangentialArrays& a, std::size_t begin,
                                       std::size_t end) {
  const double* __restrict nx = a.nx;
  const double* __restrict ny = a.ny;
  const double* __restrict nz = a.nz;
  const double* __restrict ox = a.nx_old;
  const double* __restrict oy = a.ny_old;
  const double* __restrict oz = a.nz_old;
  const double* __restrict ux = a.tx_old;
  const double* __restrict uy = a.ty_old;
  const double* __restrict uz = a.tz_old;
  const double* __restrict h_old = a.overlap_old;
  const double* __restrict twist = a.twist_rate;
  double* __restrict tx = a.tx;
  double* __restrict ty = a.ty;
  double* __restrict tz = a.tz;
  double* __restrict redo = a.redo;
#pragma GCC ivdep
  for (std::size_t c = begin; c < end; ++c) {
    const double tt = ux[c] * ux[c] + uy[c] * uy[c] + uz[c] * uz[c];
    const double inv_tt = 1.0 / tt;
    // Rodrigues about k = n_old x n_new, c = n_old . n_new.
    const double kx = oy[c] * nz[c] - oz[c] * ny[c], ky = oz[c] * nx[c] - ox[c] * nz[c],
                 kz = ox[c] * ny[c] - oy[c] * nx[c];
    const double cs = ox[c] * nx[c] + oy[c] * ny[c] + oz[c] * nz[c];
    const double d = 1.0 - cs;
    const double inv_1pc_exact = 1.0 / (1.0 + cs);  // formed for every contact: a select, no branch
    const double inv_1pc = d < 1e-5 ? 0.5 + d * (0.25 + d * 0.125) : inv_1pc_exact;
    const double s = (kx * ux[c] + ky * uy[c] + kz * uz[c]) * inv_1pc;
    double rx = ux[c] * cs + (ky * uz[c] - kz * uy[c]) + kx * s;
    double ry = uy[c] * cs + (kz * ux[c] - kx * uz[c]) + ky * s;
    double rz = uz[c] * cs + (kx * uy[c] - ky * ux[c]) + kz * s;
    // The twist about the new normal (small_angle_cos_sin's series).
    const double phi = twist[c] * dt, p2 = phi * phi;
    const double ct = 1.0 - p2 * (0.5 - p2 * (1.0 / 24.0));
    const double st = phi * (1.0 - p2 * (1.0 / 6.0 - p2 * (1.0 / 120.0)));
    const double qx = ny[c] * rz - nz[c] * ry, qy = nz[c] * rx - nx[c] * rz,
                 qz = nx[c] * ry - ny[c] * rx;
    rx = rx * ct + qx * st, ry = ry * ct + qy * st, rz = rz * ct + qz * st;
    // Into the new tangent plane, then |T| restored by the series of (1 + eps)^(-1/2).
    const double nr = nx[c] * rx + ny[c] * ry + nz[c] * rz;
    rx -= nx[c] * nr, ry -= ny[c] * nr, rz -= nz[c] * nr;
    const double eps = (rx * rx + ry * ry + rz * rz) * inv_tt - 1.0;
    const double m = 1.0 - eps * (0.5 - 0.375 * eps);
    // T = 0 stays as it is (rotate_tangential returns it), a new contact starts at 0.
    const bool old = h_old[c] > 0.0, zero = tt == 0.0;
    const double x = zero ? ux[c] : rx * m, y = zero ? uy[c] : ry * m, z = zero ? uz[c] : rz * m;
    tx[c] = old ? x : 0.0;
    ty[c] = old ? y : 0.0;
    tz[c] = old ? z : 0.0;
    const bool series = (std::abs(phi) < 1e-3) & (std::abs(eps) <= 1e-6);
    redo[c] = old & !zero & !series ? 1.0 : 0.0;
  }
}

// update_tangential_force (hertz_mindlin.hpp) after the transport, without a branch: the
// unloading scale K_T(h)/K_T(h_old) or 1, the elastic trial T - K_T du_T, and the Coulomb
// return's factor mu N / |T| or 1 (K_T = alpha_T K_N, eq. (2)).
GRANPACK_WIDE_LOOP void law_pass(const PairParams& law, double dt, const TangentialArrays& a,
                                 std::size_t begin, std::size_t end) {
  const double* __restrict nx = a.nx;
  const double* __restrict ny = a.ny;
  const double* __restrict nz = a.nz;
  const double* __restrict vx = a.vx;
  const double* __restrict vy = a.vy;
  const double* __restrict vz = a.vz;
  const double* __restrict h = a.overlap;
  const double* __restrict h_old = a.overlap_old;
  const double* __restrict k_normal = a.k_normal;
  const double* __restrict normal_force = a.normal_force;
  const double* __restrict eff_radius = a.eff_radius;
  double* __restrict tx = a.tx;
  double* __restrict ty = a.ty;
  double* __restrict tz = a.tz;
  double* __restrict vn = a.vn;
  const double ratio = law.tangential_ratio, modulus = law.modulus, mu = law.friction;
#pragma GCC ivdep
  for (std::size_t c = begin; c < end; ++c) {
    const double kt_new = ratio * k_normal[c];
    // Both sides of each test formed for every contact, one selected.
    const double kt_h_old = ratio * hertz_normal_stiffness(modulus, eff_radius[c], h_old[c]);
    const double kt_old = h[c] < h_old[c] ? kt_h_old : kt_new;
    const double unload = kt_new / kt_old;
    const double scale = kt_new < kt_old ? unload : 1.0;
    const double v_n = vx[c] * nx[c] + vy[c] * ny[c] + vz[c] * nz[c];
    vn[c] = v_n;
    const double x = tx[c] * scale - kt_new * ((vx[c] - v_n * nx[c]) * dt);
    const double y = ty[c] * scale - kt_new * ((vy[c] - v_n * ny[c]) * dt);
    const double z = tz[c] * scale - kt_new * ((vz[c] - v_n * nz[c]) * dt);
    const double tt = x * x + y * y + z * z;
    const double limit = mu * normal_force[c];
    const double coulomb = limit / std::sqrt(tt);
    const double q = tt > limit * limit ? coulomb : 1.0;
    tx[c] = x * q, ty[c] = y * q, tz[c] = z * q;
  }
}

}  // namespace

std::size_t tangential_pass(const PairParams& law, double dt, const TangentialArrays& a,
                            std::size_t begin, std::size_t count) {
  const std::size_t end = begin + count;
  transport_pass(dt, a, begin, end);
  law_pass(law, dt, a, begin, end);
  std::size_t redone = 0;
  for (std::size_t c = begin; c < end; ++c) {
    if (a.redo[c] == 0.0) continue;
    PairParams p = law;
    p.eff_radius = a.eff_radius[c];
    ContactKinematics k;
    k.normal = Vec3(a.nx[c], a.ny[c], a.nz[c]);
    k.overlap = a.overlap[c];
    k.rel_velocity = Vec3(a.vx[c], a.vy[c], a.vz[c]);
    k.twist_rate = a.twist_rate[c];
    bool sliding;
    const Vec3 t = tangential_step(p, k, a.k_normal[c], a.normal_force[c], a.vn[c], dt,
                                   Vec3(a.tx_old[c], a.ty_old[c], a.tz_old[c]),
                                   Vec3(a.nx_old[c], a.ny_old[c], a.nz_old[c]),
                                   a.overlap_old[c], sliding);
    a.tx[c] = t[0], a.ty[c] = t[1], a.tz[c] = t[2];
    ++redone;
  }
  return redone;
}

}  // namespace granpack
