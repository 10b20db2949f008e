#pragma once
// Positions finer than one double: x = hi + lo with |lo| <= ulp(hi) / 2 (a "double-double"
// coordinate), and the separation of two nearby grains computed from them without losing
// the low parts.
//
// Why (docs/solvers.md, "Round-off floor"): a double position of magnitude L is known to
// ulp(L) ~ 1.1e-16 L. At 10 kPa an overlap is h ~ 2.5e-5 a, so every normal force carries
// dN / N = (3/2) ulp(L) / h; with L ~ 16 a (n = 4000) that is a force residual of
// ~2e-10 P a^2 that no solver can remove by moving grains on the grid of doubles. Storing
// the sub-ulp part and forming x_j - x_i with error-free transformations (Knuth's TwoSum)
// leaves an error ulp(|r|) ~ 1.1e-16 x 2a (L / 2a = 8x less at n = 4000), and computing
// h = R_i + R_j - |r| from r in double-double removes the last cancellation: h to ~ulp(h).
//
// These are exact-arithmetic identities; they must not be compiled with -ffast-math
// (which would reassociate them away).
#include <cmath>

#include "model/vec.hpp"

namespace granpack::fine {

// s + e = a + b exactly, s = fl(a + b).
inline void two_sum(double a, double b, double& s, double& e) {
  s = a + b;
  const double bb = s - a;
  e = (a - (s - bb)) + (b - bb);
}

// (hi, lo) <- (hi, lo) + d, renormalised so that |lo| <= ulp(hi) / 2.
inline void add(double& hi, double& lo, double d) {
  double s, e;
  two_sum(hi, d, s, e);
  e += lo;
  hi = s + e;
  lo = e - (hi - s);
}

inline void add(Vec3& hi, Vec3& lo, const Vec3& d) {
  for (int a = 0; a < 3; ++a) add(hi[a], lo[a], d[a]);
}

// (hi, lo) <- (hi, lo) (1 + e): the affine map of a cell strain e, to double-double accuracy.
inline void scale(Vec3& hi, Vec3& lo, const Vec3& e) {
  for (int a = 0; a < 3; ++a) add(hi[a], lo[a], (hi[a] + lo[a]) * e[a]);
}

// Minimum-image separation x_j - x_i along one axis of length L + L_lo (same image as
// Cell::minimum_image), with the low parts kept: returns r = fl(r_exact) and sets `low` to
// the rounding r_exact - r (|low| <= ulp(r) / 2, up to the last bits of the low parts).
inline double separation(double xi, double li, double xj, double lj, double length,
                         double length_lo, double& low) {
  double s, e;
  two_sum(xj, -xi, s, e);
  const double k = nearest_integer(s / length);
  const double shift = k * length;
  // k (L + L_lo) = shift + shift_err (exactly up to k L_lo's rounding)
  const double shift_err = std::fma(k, length, -shift) + k * length_lo;
  double s2, e2;
  two_sum(s, -shift, s2, e2);
  const double small = (e + e2 - shift_err) + (lj - li);
  const double r = s2 + small;
  low = small - (r - s2);
  return r;
}

// Overlap h = R_i + R_j - |r| of the separation r + r_lo without the cancellation of
// R_i + R_j against |r|: |r|^2 by exact products (fma) and sums, |r| by one Newton
// correction of the square root, so h is known to ~ulp(h) instead of ulp(2R). At 1 kPa
// (h ~ 5e-6 a) that is the difference between dN / N ~ 6e-11 and ~1e-16.
inline double overlap(const Vec3& r, const Vec3& r_lo, double ri, double rj) {
  double s_hi = 0.0, s_lo = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double sq = r[a] * r[a];
    const double sq_err = std::fma(r[a], r[a], -sq);
    double t, e;
    two_sum(s_hi, sq, t, e);
    s_hi = t;
    s_lo += e + sq_err + 2.0 * r[a] * r_lo[a];
  }
  const double d = std::sqrt(s_hi);
  if (d == 0.0) return ri + rj;
  const double d_lo = (std::fma(-d, d, s_hi) + s_lo) / (2.0 * d);  // |r| = d + d_lo
  double rs, rs_err;
  two_sum(ri, rj, rs, rs_err);
  return ((rs - d) + rs_err) - d_lo;  // rs - d is exact when touching (Sterbenz)
}

// (hi, lo) folded into the cell [0, L + L_lo) along each axis, the rounding of the fold
// moved into lo; hi ends in [0, L).
inline void wrap(Vec3& hi, Vec3& lo, const Vec3& length, const Vec3& length_lo) {
  for (int a = 0; a < 3; ++a) {
    const double L = length[a];
    const double k = std::floor(hi[a] / L);
    if (k != 0.0) {
      const double shift = k * L;
      add(hi[a], lo[a], -shift);
      add(hi[a], lo[a], -std::fma(k, L, -shift) - k * length_lo[a]);
    }
    if (hi[a] < 0.0) {
      add(hi[a], lo[a], L);
      add(hi[a], lo[a], length_lo[a]);
    }
    // -tiny + L rounds to L: hi = 0 exactly, the remainder stays in lo (keeps hi in [0, L)).
    if (hi[a] >= L) {
      hi[a] -= L;
      lo[a] -= length_lo[a];
    }
  }
}

}  // namespace granpack::fine
