#pragma once
// Common small types. Eigen types at API boundaries (STYLE.md 12).
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace granpack {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// std::nearbyint(x) (round to nearest, ties to even) for |x| < 2^51, inline: adding and
// subtracting 1.5 * 2^52 leaves x rounded to an integer in the current rounding mode, as
// nearbyint does; a zero result is +0 where nearbyint gives -0 for x in [-0.5, -0] (no
// difference to r - L k). The portable x86-64 build has no SSE4.1 roundsd, so
// std::nearbyint is a libm call, three per listed pair of the DEM's minimum image: this
// made the DEM step 1.35x faster frictionless and ~1.15x with friction, with the same
// bits (n = 4000, 2026-12-18; docs/performance.md). (A guard for larger |x| with
// std::copysign cost more than the call.) NaN and infinities pass through. Needs IEEE
// arithmetic as written (no -ffast-math, which would fold the two additions).
inline double nearest_integer(double x) {
  constexpr double kShift = 6755399441055744.0;  // 1.5 * 2^52
  const double y = x + kShift;
  return y - kShift;
}

}  // namespace granpack
