#pragma once
// Preparation procedures of paper I, recalled in section II.D and Table I of the paper
// (docs/protocols.md describes each step and its parameters):
//   A  compression of a granular gas with mu = 0 (lubricated assembly: RCP, z* ~ 6)
//   B  the same with mu0 = 0.02 (imperfect lubrication: Phi ~ 0.627, z* ~ 5.8)
//   C  "vibration": a dense state made as A is tapped (small homogeneous dilation, random
//      agitation, recompression with mu = 0.3): Phi close to A, z* as low as D
//   D  compression of a granular gas with mu = 0.3 (loose, z* ~ 4.5)
// The gas is compressed by the stress-controlled cell at the target pressure, its strain
// rate bounded by inertia_max, until the paper's equilibrium criteria hold. The state
// keeps the friction coefficient it was assembled with (0, mu0, 0.3, 0.3); quasistatic
// steps (relax --mu, cycle --mu) set the final mu = 0.3 ("the lubricant ceases to
// operate", section III.A). A0 is not a preparation: it is an A state cycled with mu = 0.
#include <cstdint>
#include <string>

#include "dem/dem_options.hpp"
#include "model/packing.hpp"
#include "protocol/granular_gas.hpp"

namespace granpack {

enum class Protocol { A, B, C, D };
Protocol protocol_from_string(const std::string& s);  // throws InputError
std::string to_string(Protocol p);

// The taps of protocol C. Each tap, from an equilibrium state at pressure P:
//   1. homogeneous dilation: cell lengths and positions scaled by (1 + dilation), which
//      opens every contact (typical deflection a / kappa ~ 3e-5 a at 10 kPa) while every
//      grain stays in its cage (gaps ~ dilation a);
//   2. agitation: random velocities (Gaussian, zero total momentum) of rms speed
//      agitation * sqrt(a^3 P / m), no spin; a grain then travels ~ agitation a in the
//      time sqrt(m/(aP));
//   3. free agitation for agitation_time * sqrt(m/(aP)) in the fixed cell, with mu =
//      friction (the collisions are strongly damped, zeta = 0.98);
//   4. recompression at P by the stress-controlled cell, mu = friction, I <= inertia_max,
//      to equilibrium by the paper's criteria.
// The first tap starts from the mu = 0 state of protocol A at P. Grains jostled within
// their cages come back into contact one by one, and friction stabilises them with fewer
// contacts than the frictionless network had: the density of A is nearly kept (the
// arrangement hardly changes) while the coordination falls to that of D.
struct VibrationOptions {
  int taps = 1;                // number of dilation/agitation/recompression cycles, >= 1
  double dilation = 1e-3;      // relative length increase per tap, (0, 0.2)
  // rms speed, in sqrt(a^3 P/m) = a / sqrt(m/(aP)), [0, 1e4). The default is the
  // calibration of docs/protocols.md (a violent shake: kinetic energy 50 a^3 P per grain,
  // dissipated within a few damped collisions in the cage).
  double agitation = 10.0;
  double agitation_time = 0;   // free agitation before recompression, in sqrt(m/(aP)), >= 0
  double friction = 0.3;       // mu during agitation and recompression (the state's mu)
  void validate() const;
};

struct PreparationOptions {
  Protocol protocol = Protocol::A;
  GasOptions gas;        // n, seed, diameter, material (friction is set by the protocol)
  double pressure = 1e4; // Pa (paper: 10 kPa for A and C, 1 kPa for B and D)
  // Bound on I while the gas is compressed; the final approach to equilibrium is under
  // the same bound. Fast enough for mu = 0 to reach RCP (paper I).
  double inertia_max = 1e-2;
  // rms speed of the initial gas (A, B, D), in sqrt(a^3 P/m), Gaussian, zero total
  // momentum, no spin; 0: the gas starts at rest. [0, 1e4).
  double gas_agitation = 0.0;
  // Assembling friction of protocol B, mu0 (paper: 0.02). Protocol D uses
  // gas.material.friction (0.3), A uses 0, C uses vibration.friction after the taps.
  double friction_b = 0.02;
  VibrationOptions vibration;  // protocol C
  DemOptions dem;        // criteria, step budget, progress; pressure/inertia set from above
  void validate() const;
};

struct PreparationResult {
  Packing packing;
  DemSummary summary;  // of the last relaxation; steps and wall time summed over all
  int stages = 1;      // relaxations run (C: 1 + taps)
};

PreparationResult prepare(const PreparationOptions& options);

// The taps of protocol C (VibrationOptions) applied to `packing`, an equilibrium state at
// options.pressure (prepare() runs them on its A state). Adds the cost of each stage to
// `summary` (which ends as the last relaxation's) and returns the number of relaxations
// run; stops early if one fails or is interrupted.
int vibrate(Packing& packing, const PreparationOptions& options, DemSummary& summary);

// Step 1-2 of a tap (VibrationOptions): dilates `packing` by (1 + dilation), clears the
// contact history (every contact opens) and gives random velocities of rms speed
// agitation * sqrt(a^3 P / m) with zero total momentum, drawn from `seed`.
void dilate_and_agitate(Packing& packing, double dilation, double agitation, double pressure,
                        std::uint64_t seed);

}  // namespace granpack
