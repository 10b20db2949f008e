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
#include <functional>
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
//      agitation_friction (the collisions are strongly damped, zeta = 0.98);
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
  // mu during the free agitation (step 3) alone, e.g. 0 for a lubricated shake before the
  // recompression at `friction`; < 0: `friction`.
  double agitation_friction = -1.0;

  template <class Self, class Visit>
  static void for_each_field(Self& o, Visit&& visit) {
    const char* g = kPreparation;
    visit(FieldInfo("taps", "Protocol C: number of taps (dilation, agitation, recompression)")
              .in(closed_open_range(1.0, 1e6)).grouped(g),
          o.taps);
    visit(FieldInfo("dilation", "Protocol C: homogeneous dilation of each tap, relative increase "
                                "of the cell lengths and positions")
              .in(open_range(0.0, 0.2)).grouped(g),
          o.dilation);
    visit(FieldInfo("agitation", "Protocol C: rms speed of the random velocities given after the "
                                 "dilation, in sqrt(a^3 P/m) (~ sqrt(P/rho))")
              .in(closed_open_range(0.0, 1e4)).grouped(g),
          o.agitation);
    visit(FieldInfo("agitation_time", "Protocol C: free agitation in the fixed dilated cell before "
                                      "the recompression, in sqrt(m/(aP))")
              .in(closed_open_range(0.0, 1e6)).grouped(g),
          o.agitation_time);
    visit(FieldInfo("tap_mu", "Protocol C: friction coefficient during agitation and "
                              "recompression (the state's mu)")
              .in(closed_open_range(0.0, 10.0)).grouped(g),
          o.friction);
    visit(FieldInfo("agitation_mu", "Protocol C: friction coefficient during the free agitation "
                                    "alone (e.g. 0 for a lubricated shake before the "
                                    "recompression at --tap-mu); negative: --tap-mu")
              .in(closed_open_range(-1.0, 10.0)).grouped(g),
          o.agitation_friction);
  }
  void validate() const;
};

// Where a preparation stands: what prepare() must still run to finish it.
struct PreparationStage {
  enum class Phase {
    Start,          // the stage has not begun (a tap: dilation and agitation to do)
    Agitation,      // tap `tap` is in its free agitation (agitation_time > 0)
    Recompression,  // the stage's stress-controlled relaxation (tap 0: the gas's)
  };
  int tap = 0;  // 0: the gas compression; t >= 1: tap t of protocol C
  Phase phase = Phase::Start;
  long agitation_steps = 0;  // free-agitation steps of tap `tap` already run
};
std::string to_string(PreparationStage::Phase phase);
PreparationStage::Phase phase_from_string(const std::string& s);  // throws InputError

// A preparation checkpoint: a state written while stage `stage` ran, and the cost so far.
struct PreparationResume {
  Packing packing;
  PreparationStage stage;
  long steps = 0;             // DEM steps of every stage so far
  double wall_seconds = 0.0;  // their wall time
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
                         // (the step budget applies to each relaxation, also a resumed one)
  // Called with the state, the stage it is in, and the steps and wall time of the whole
  // preparation so far — what prepare() needs to resume (empty: none): at most every
  // dem.checkpoint_seconds of each relaxation, and at the start of every tap of C (phase
  // Start, the equilibrium to be shaken). dem.checkpoint is ignored (this one replaces it).
  std::function<void(const PreparationResume&)> checkpoint;

  // The preparation's fields (model/option_fields.hpp): its own, the gas's, the material's
  // (friction as mu_d, protocol D's; the elastic limit is no preparation's) and protocol
  // C's. The DEM's are dem's own list; a record keeps both (tools/cli/preparation_record).
  template <class Self, class Visit>
  static void for_each_field(Self& o, Visit&& visit) {
    visit(FieldInfo("protocol", "Preparation procedure: A, B, C or D"),
          choice(o.protocol, {"A", "B", "C", "D"}, to_string, protocol_from_string));
    GasOptions::for_each_field(o.gas, visit);
    visit(FieldInfo("pressure", "Final pressure P, Pa (paper: 1e4 for A and C, 1e3 for B and D)")
              .in(above(0.0)).abbreviated('p'),
          o.pressure);
    visit(FieldInfo("imax", "Bound on I = eps_dot sqrt(m/(aP)) while the gas is compressed "
                            "and relaxed")
              .in(open_range(0.0, 1.0)).grouped(kPreparation),
          o.inertia_max);
    visit(FieldInfo("gas_agitation", "rms speed of the initial gas, in sqrt(a^3 P/m) "
                                     "(~ sqrt(P/rho)); 0: at rest")
              .in(closed_open_range(0.0, 1e4)).grouped(kPreparation),
          o.gas_agitation);
    visit(FieldInfo("mu0", "Assembling friction coefficient of protocol B (paper: 0.02)")
              .in(closed_open_range(0.0, 10.0)).grouped(kPreparation),
          o.friction_b);
    Material::for_each_field(o.gas.material, [&visit](FieldInfo f, auto&& member) {
      if (f.name == "elastic_limit") return;
      if (f.name == "mu")
        f = FieldInfo("mu_d", "Assembling friction coefficient of protocol D (paper: 0.3)")
                .in(f.range).grouped(kPreparation);
      visit(f, member);
    });
    VibrationOptions::for_each_field(o.vibration, visit);
  }
  void validate() const;
};

struct PreparationResult {
  Packing packing;
  DemSummary summary;  // of the last relaxation; steps and wall time summed over all
  int stages = 1;      // relaxations run (C: 1 + taps), this call only
  PreparationStage stage;  // the stage it stopped in (the last one when it converged)
};

// Runs the preparation from a new granular gas or, given `from` (a checkpoint or the
// state an interrupted call returned, with its stage), from there on: the stage in
// progress continues from the state, then the remaining stages run as they would have.
PreparationResult prepare(const PreparationOptions& options,
                          const PreparationResume* from = nullptr);

// The taps of protocol C (VibrationOptions) applied to `packing`, an equilibrium state at
// options.pressure (prepare() runs them on its A state). Adds the cost of each stage to
// `summary` (which ends as the last relaxation's) and returns the number of relaxations
// run; stops early if one fails or is interrupted.
// `stage` (default: tap 1, Start) is where to begin and ends as where it stopped;
// `packing` must be the state of that stage (at Start: the equilibrium the tap shakes).
int vibrate(Packing& packing, const PreparationOptions& options, DemSummary& summary,
            PreparationStage* stage = nullptr);

// Step 1-2 of a tap (VibrationOptions): dilates `packing` by (1 + dilation), clears the
// contact history (every contact opens) and gives random velocities of rms speed
// agitation * sqrt(a^3 P / m) with zero total momentum, drawn from `seed`.
void dilate_and_agitate(Packing& packing, double dilation, double agitation, double pressure,
                        std::uint64_t seed);

}  // namespace granpack
