#pragma once
// What each function of the module takes, as the CLI sub-command of its name does: the
// Options structs the command registers with add_fields (their field lists give the
// keywords), and the command's own options that are no Options struct's fields (the
// few lists below, with the CLI's names and ranges). take_* registers them all with a
// Keywords; granpack.keywords(function) lists what it saw.
#include <cstdint>
#include <vector>

#include "analysis/bond_order.hpp"
#include "analysis/force_distribution.hpp"
#include "analysis/gap_coordination.hpp"
#include "analysis/pair_correlation.hpp"
#include "analysis/rattler_push.hpp"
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

// granpack analyze: --pressure, --rigidity, the criteria and the backbone's fields, the
// distributions and bond order: the CLI's --pf FILE, --gr FILE, --zh FILE and
// --bond-order[-csv] FILE are flags here (the tables come back as arrays), with their
// Options' fields (gr_phi0 and zh_phi0 are phi0, as --phi0 sets both); and the force
// networks, --force-bounds K and --min-energy[-csv FILE] (a flag, the table as arrays).
struct AnalyzeCall {
  double pressure = 0.0;  // 0: the state's
  bool rigidity = false;
  bool pf = false, gr = false, zh = false, bond_order = false;
  double phi0 = 0.0;  // 0: no rescaling
  int force_bounds = 0;  // contacts bounded (0: none)
  bool min_energy = false;
  AnalysisOptions analysis;
  ForceDistributionOptions pf_options;
  PairCorrelationOptions gr_options;
  GapCoordinationOptions zh_options;
  RattlerPushOptions push;
  BondOrderOptions bonds;

  template <class Self, class Visit>
  static void for_each_field(Self& o, Visit&& visit) {
    visit(FieldInfo("pressure", "Pressure P of the equilibrium criteria, Pa (0: the state's)")
              .in(at_least(0.0)),
          o.pressure);
    visit(FieldInfo("rigidity", "Also the backbone's rigidity (result key \"rigidity\")"),
          o.rigidity);
    visit(FieldInfo("pf", "Also P(f), f = N/<N> over the backbone contacts (result key \"pf\": "
                          "f_center, density, count)").grouped(kDistributions),
          o.pf);
    visit(FieldInfo("gr", "Also g(r) of the centres (result key \"gr\": r, r_star, g, count, "
                          "cumulative; r in a)").grouped(kDistributions),
          o.gr);
    visit(FieldInfo("zh", "Also z^I(h) and z^II(h), the rattlers pushed against the backbone "
                          "(result key \"zh\": h, zI, zII[, h_star]; h in a)")
              .grouped(kDistributions),
          o.zh);
    visit(FieldInfo("phi0", "Phi0 of r* = r (Phi/Phi0)^(1/3) and h* = (Phi/Phi0)^(1/3) (a + h) - "
                            "a (0: no rescaling)")
              .in(closed_open_range(0.0, 1.0)).grouped(kDistributions),
          o.phi0);
    visit(FieldInfo("bond_order", "Also the bond-orientational order (result keys "
                                  "\"bond_order\" and \"bond_order_grains\")")
              .grouped(kBondOrder),
          o.bond_order);
    // analyze --force-bounds's range (tools/cli/cmd_analyze.cpp), or 0.
    visit(FieldInfo("force_bounds", "Also the range of N of this many backbone contacts over "
                                    "every admissible force network of the frozen backbone "
                                    "(Ipopt; result key \"force_bounds\"; 0: none)")
              .in(zero_or(closed_range(1.0, 1e5))).grouped("Force networks"),
          o.force_bounds);
    visit(FieldInfo("min_energy", "Also the minimum-elastic-energy force network of the frozen "
                                  "backbone (Ipopt; result keys \"min_energy\" and "
                                  "\"min_energy_contacts\")")
              .grouped("Force networks"),
          o.min_energy);
  }
};
void take_analyze(Keywords& k, AnalyzeCall& c);

// analyze --push-rattlers: the backbone's fields and RattlerPushOptions (push_seed, ...).
struct PushCall {
  BackboneOptions backbone;
  RattlerPushOptions push;
};
void take_push(Keywords& k, PushCall& c);

// granpack moduli: ModuliOptions (contacts, eigenvalues, rattler_threshold, ...).
struct ModuliCall {
  ModuliOptions moduli;
};
void take_moduli(Keywords& k, ModuliCall& c);

}  // namespace granpack::python
