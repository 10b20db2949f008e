#pragma once
// Where a relaxation has left the model (STYLE.md 8: a numerical failure is a status, not
// an exception): the DEM and Newton loops ask after each check whether the state is still
// one the Hertz-Mindlin model of paper section II describes, and stop as
// Termination::NumericalFailure with the message when it is not.
#include <string>

#include "analysis/contact_stress.hpp"
#include "analysis/equilibrium.hpp"
#include "model/packing.hpp"

namespace granpack {

struct RunawayLimits {
  // Small strain (analysis/contact_stress.hpp): the largest h / (R_i + R_j).
  double max_overlap_ratio = kMaxOverlapRatio;
  // No packing of spheres fills more than the cell: Phi > 1 is overlap, not packing (a
  // cell shrinking around too few grains ends there).
  double max_solid_fraction = 1.0;
  // Loads far out of scale with the target P: residual force in P a^2, moment in P a^3,
  // stress error |sigma_aa - P|/P, kinetic energy in P a^3 per grain. A relaxation starts
  // at most a few decades from P (a cycle step is sqrt(10)) and damping only lowers them;
  // past 1e12 they grow without bound, or P is so far from the state that the cell, at
  // its strain-rate bound I_max sqrt(aP/m), cannot reach it.
  double max_load_ratio = 1e12;
};

// A stress needs a contact network, and a periodic cell longer than two largest diameters
// (the minimum-image bound, Packing::validate) leaves n grains the solid fraction
// Phi <= sum V_i / (2 d_max)^3 (n pi/48 for equal spheres) at most. Below
// kMinNetworkSolidFraction, under random loose packing (0.55) with a margin, no network
// can form: throws InputError "N grains cannot hold a stress ... (at least M)".
constexpr double kMinNetworkSolidFraction = 0.5;
void require_enough_grains(const Packing& packing);

// "" while `packing` (at DEM or Newton step `step`, with `residual` its last equilibrium
// check at the target pressure and `max_normal_stiffness` the largest contact stiffness
// K_N, N/m, 0 if unknown) is inside `limits`; else what left them, as "step S: grain K:
// non-finite velocity", "step S: grains I and J overlap by h/a = 0.13 (small-strain bound
// 0.1)", "step S: solid fraction 1.4 > 1" or "step S: kinetic energy 1e+295 P a^3 per
// grain (bound 1e+12)".
std::string runaway_check(const Packing& packing, const EquilibriumReport& residual,
                          double max_normal_stiffness, long step,
                          const RunawayLimits& limits = {});

}  // namespace granpack
