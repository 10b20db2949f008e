#pragma once
// What each function of the module takes, as the CLI sub-command of its name does: the
// Options structs the command registers with add_fields (their field lists give the
// keywords), and the command's own options that are no Options struct's fields (the
// few lists below, with the CLI's names and ranges). take_* registers them all with a
// Keywords; granpack.keywords(function) lists what it saw.
#include <cstdint>
#include <vector>

#include "analysis/state_report.hpp"
#include "keywords.hpp"
#include "moduli/fixed_strain.hpp"
#include "moduli/moduli_options.hpp"
#include "protocol/cycle_run.hpp"
#include "protocol/preparation.hpp"
#include "relax/relaxer.hpp"

namespace granpack::python {

// granpack relax: RelaxOptions (solver, the DEM, Newton, auto and minimiser fields, the
// criteria), relax's own --pressure, --mu, --dilate, --agitate, --seed and --strain, and
// the strained cell's FixedStrainOptions (strain_stick; its strain_xx, ... are --strain's,
// its strain_tol is newton_tol).
struct RelaxCall {
  double pressure = 0.0;  // required
  double mu = -1.0;       // < 0: the state's
  double dilate = 0.0, agitate = 0.0;
  std::uint64_t seed = 1;
  std::vector<double> strain;  // exx, eyy, ezz (empty: the stress-controlled cell)
  RelaxOptions relax;
  FixedStrainOptions strained;
  RelaxCall() { relax.dem.inertia_max = 1e-3; }  // relax's default --imax (add_dem_options)

  template <class Self, class Visit>
  static void for_each_field(Self& o, Visit&& visit) {
    visit(FieldInfo("pressure", "Target pressure P, Pa (required)").in(above(0.0)), o.pressure);
    visit(FieldInfo("mu", "Friction coefficient for this run (default: the state's)")
              .in(at_least(0.0)),
          o.mu);
    visit(FieldInfo("dilate", "Before relaxing, dilate the state homogeneously by (1 + this), "
                              "every contact opened (protocol C's tap)")
              .in(closed_range(0.0, 0.2)).grouped(kPreparation),
          o.dilate);
    visit(FieldInfo("agitate", "With dilate: random velocities of this rms speed, in "
                               "sqrt(a^3 P/m)")
              .in(closed_range(0.0, 1e4)).grouped(kPreparation),
          o.agitate);
    visit(FieldInfo("seed", "Random seed of agitate").grouped(kPreparation), o.seed);
    // relax --strain's range (tools/cli/relax_strain.cpp), on each of the three.
    visit(FieldInfo("strain", "(exx, eyy, ezz): strain the cell (L_a -> (1 + e_a) L_a) and "
                              "hold it fixed while the grains relax, with any solver (the "
                              "stress criterion is left out; pressure sets the criteria's units)")
              .in(closed_range(-0.0999999, 0.0999999)),
          o.strain);
  }
};
void take_relax(Keywords& k, RelaxCall& c);

// granpack prepare: the gas, protocol C's taps, DEM and the criteria from their lists,
// and prepare's own --protocol, --pressure, --mu0, --gas-agitation and material options.
struct PrepareCall {
  PreparationOptions prep;  // its field list: the procedure, gas, P, material, taps
};
void take_prepare(Keywords& k, PrepareCall& c);

// granpack cycle: CycleOptions, the back-ends' fields, the criteria, DEM's (but imax and
// imax_contraction, set per level), CycleRunOptions' (collapse_ratio, vtu, ...), and
// --moduli with ModuliOptions' contacts. DIR is the function's `out` argument.
struct CycleCall {
  CycleRunOptions run;
  bool moduli = false;           // cycle --moduli
  ModuliOptions moduli_options;  // its --contacts

  template <class Self, class Visit>
  static void for_each_field(Self& o, Visit&& visit) {
    visit(FieldInfo("moduli", "At the end, the elastic moduli of every finished level (K, G, "
                              "K_V, G_V) in out/moduli.csv, one row per level"),
          o.moduli);
  }
};
void take_cycle(Keywords& k, CycleCall& c);

// granpack analyze: --pressure, --rigidity and the criteria.
struct AnalyzeCall {
  double pressure = 0.0;  // 0: the state's
  bool rigidity = false;
  AnalysisOptions analysis;

  template <class Self, class Visit>
  static void for_each_field(Self& o, Visit&& visit) {
    visit(FieldInfo("pressure", "Pressure P of the equilibrium criteria, Pa (0: the state's)")
              .in(at_least(0.0)),
          o.pressure);
    visit(FieldInfo("rigidity", "Also the backbone's rigidity (result key \"rigidity\")"),
          o.rigidity);
  }
};
void take_analyze(Keywords& k, AnalyzeCall& c);

// granpack moduli: ModuliOptions (contacts, eigenvalues, rattler_threshold, ...).
struct ModuliCall {
  ModuliOptions moduli;
};
void take_moduli(Keywords& k, ModuliCall& c);

}  // namespace granpack::python
