#pragma once
// How much of the Coulomb cone a contact uses: the mobilisation |T| / (mu N) in [0, 1]
// (|T| <= mu N, DESIGN.md "The model"), and whether it slides (sits at the limit). Used
// by the contact-network outputs (io/vtu_writer, the Python contacts).
#include <cmath>
#include <limits>

namespace granpack {

// |T| >= (1 - this) mu N counts as sliding: the default of the rigidity analysis
// (network/rigidity.hpp, RigidityOptions::sliding_tolerance).
constexpr double kSlidingTolerance = 1e-6;

// |T| / (mu N), dimensionless; NaN when mu N = 0 (no cone: frictionless or no load).
inline double mobilization(double tangential_norm, double normal_force, double friction) {
  const double limit = friction * normal_force;
  return limit > 0.0 ? tangential_norm / limit : std::numeric_limits<double>::quiet_NaN();
}

inline bool is_sliding(double tangential_norm, double normal_force, double friction) {
  return normal_force > 0.0 && friction > 0.0 &&
         tangential_norm >= (1.0 - kSlidingTolerance) * friction * normal_force;
}

}  // namespace granpack
