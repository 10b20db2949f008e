#pragma once
// Forcing term of the inexact Newton: GMRES stops at |f~ - K~ dq|_2 <= eta |f~|_2.
#include <algorithm>

namespace granpack {

// Eisenstat & Walker (1996), choice 2: eta = 0.9 (|f| / |f_prev|)^2, within [1e-10,
// eta_max] (their safeguard max(eta, 0.9 eta_prev^2), for 0.9 eta_prev^2 > 0.1, cannot act
// with eta_max <= 1e-3). Then the termination safeguard (Kelley 1995, section 6.3): no
// oversolving of the last step. eta |f| below `terminal`, the largest linear residual that
// still meets the stopping test (same units as f), buys only decades past the target, so
// eta is raised to terminal / |f| (still at most eta_max). fnorm_prev <= 0: the first
// iteration of a residual function (an increment's start, new statuses): eta_max.
inline double forcing_term(double fnorm, double fnorm_prev, double terminal, double eta_max) {
  if (!(fnorm_prev > 0.0) || !(fnorm > 0.0)) return eta_max;
  const double r = fnorm / fnorm_prev;
  const double eta = std::clamp(0.9 * r * r, 1e-10, eta_max);
  return std::clamp(terminal / fnorm, eta, eta_max);
}

}  // namespace granpack
