#pragma once
// Irreversibility of a pressure cycle (paper section III.B, Fig. 6 and eq. (14)).
//
//   Delta Phi_irr(P) = Phi_down(P) - Phi_up(P)
// at equal pressure, between the decompression (down) and compression (up) branches:
// "increment of packing fraction gained between the two states of equal pressure, reached
// at growing and at decreasing P" (positive = denser on the way down). It is evaluated at
// the pressures of the up branch that lie within the range of the down branch; the down
// value is taken at a matching level (relative difference <= level_tolerance) or else
// interpolated linearly in log P between the neighbouring down levels.
//   Delta w~_ext = (pi / 6) int Delta Phi_irr(P) dP / (E~ Phi^2),               eq. (14)
// the energy per grain, in E~ a^3, fed into the packing over the cycle: the work
// -oint P dOmega / n with Omega = n (pi a^3 / 6) / Phi, integrated by parts; the boundary
// term P0 (1/Phi_start - 1/Phi_end) pi a^3 / 6 of an open cycle is left out, as in the
// paper. Trapezoid rule in P over the evaluation points, Phi = (Phi_up + Phi_down) / 2.
// Positive Delta Phi_irr (denser at decreasing P) means energy fed in.
#include <vector>

namespace granpack {

struct BranchPoint {
  double pressure = 0;  // P, Pa (> 0)
  double phi = 0;       // Phi
};

struct IrreversibilityOptions {
  double level_tolerance = 1e-6;  // relative, for matching pressure levels. Range [0, 0.1).
  void validate() const;
};

struct PhiDifference {
  double pressure = 0;  // Pa
  double phi_up = 0;
  double phi_down = 0;   // matched or interpolated in log P
  double delta_phi = 0;  // phi_down - phi_up
  bool interpolated = false;
};

struct CycleIrreversibility {
  std::vector<PhiDifference> points;  // increasing P
  double delta_w_ext = 0;             // eq. (14), in E~ a^3 per grain
};

// up, down: the branches in any order (sorted here by P). effective_modulus: E~, Pa.
// Throws InputError on non-positive or non-finite P or Phi, duplicate pressures in one
// branch, E~ <= 0, or branches whose pressure ranges do not overlap.
CycleIrreversibility cycle_irreversibility(const std::vector<BranchPoint>& up,
                                           const std::vector<BranchPoint>& down,
                                           double effective_modulus,
                                           const IrreversibilityOptions& options = {});

}  // namespace granpack
