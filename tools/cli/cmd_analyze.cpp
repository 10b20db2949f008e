// granpack analyze: measure a state (section II.C-D quantities and residuals), and on
// request the per-state distributions of section III: P(f), g(r), z^I(h) and z^II(h).
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include "analysis/bond_order.hpp"
#include "analysis/elastic_energy.hpp"
#include "analysis/force_distribution.hpp"
#include "analysis/gap_coordination.hpp"
#include "analysis/pair_correlation.hpp"
#include "commands.hpp"
#include "field_options.hpp"
#include "io/state_io.hpp"
#include "model/errors.hpp"
#include "network/force_bounds.hpp"
#include "network/min_energy_forces.hpp"
#include "network/rigidity.hpp"
#include "progress.hpp"
#include "protocol/result_json.hpp"
#include "shared_options.hpp"

namespace granpack::cli {

namespace {
struct AnalyzeArgs {
  std::string input;
  double pressure = 0.0;
  bool json = false;
  bool rigidity = false;
  int force_bounds = 0;
  bool min_energy = false, quiet = false, bounds_log = false, bond_order = false;
  std::string min_energy_file;
  AnalysisOptions analysis;
  std::string pf_file, gr_file, zh_file, pushed_file, bond_order_file;
  double phi0 = 0.0;
  ForceDistributionOptions pf;
  PairCorrelationOptions gr;
  GapCoordinationOptions zh;
  RattlerPushOptions push;
  BondOrderOptions bonds;
};

// Opens `path` for writing; InputError naming the file on failure.
std::ofstream open_csv(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw InputError("cannot write " + path);
  out.precision(10);
  return out;
}

void close_csv(std::ofstream& out, const std::string& path) {
  out.close();
  if (!out) throw InputError("cannot write " + path);
}
}  // namespace

namespace {

constexpr const char* kAnalyzeHelp =
    "Measure a state: Phi, z, z*, x0 (rattlers), Z(2), M1, M2, w~ and Z~(5/3) "
    "(eqs. 12-13), stress and the equilibrium residuals of its elastic contact forces; "
    "optionally P(f), g(r), z^I(h) and z^II(h) as CSV tables.";

constexpr const char* kForceNetworks = "Force networks";

// The state, the reference pressure and criteria of the equilibrium test, the output.
void add_measure_options(CLI::App* sub, AnalyzeArgs& a) {
  sub->add_option("input", a.input, "State file (.gps native, .xyz extended XYZ, .data LAMMPS "
                  "data, .dump LAMMPS dump)")
      ->required()->check(CLI::ExistingFile);
  sub->add_option("--pressure,-p", a.pressure,
                  "Reference P of the equilibrium test, Pa (default: the state's target "
                  "pressure, else its mean stress)")
      ->check(CLI::PositiveNumber);
  add_fields(sub, a.analysis.criteria);
  add_fields(sub, a.analysis.backbone);  // --force-threshold, --min-contacts
  sub->add_flag("--json", a.json, "Print the result as JSON");
  sub->add_flag("--quiet,-q", a.quiet, "No progress lines on stderr (--force-bounds: one a contact)");
}

// P(f), g(r), z^I(h) and z^II(h) as CSV tables, the pushed state.
void add_distribution_options(CLI::App* sub, AnalyzeArgs& a) {
  const char* g = kDistributions;
  sub->add_option("--pf", a.pf_file, "Write the normal force distribution P(f), f = N/<N> over "
                  "the backbone contacts, as CSV (f_center,density,count); density integrates to 1")
      ->group(g);
  sub->add_option("--gr", a.gr_file, "Write the pair correlation g(r) of the centres as CSV "
                  "(r,r_star,g,count,cumulative), r in mean diameters a")
      ->group(g);
  sub->add_option("--zh", a.zh_file, "Write the gap-dependent coordination numbers as CSV "
                  "(h,zI,zII[,h_star]), h in a; zII after pushing the rattlers against the backbone")
      ->group(g);
  sub->add_option("--push-rattlers", a.pushed_file, "Write the state with every rattler pushed "
                  "against the backbone in a random direction (the z^II configuration) to this "
                  "state file")
      ->group(g);
  sub->add_option("--phi0", a.phi0, "Phi0 of the rescalings r* = r (Phi/Phi0)^(1/3) (--gr) and "
                  "h* = (Phi/Phi0)^(1/3) (a + h) - a (--zh, adds an h_star column); default: no "
                  "rescaling")
      ->check(CLI::Range(0.0, 1.0))->group(g);
  add_fields(sub, a.pf);
  add_fields(sub, a.gr);
  add_fields(sub, a.zh);
  add_fields(sub, a.push);
}

// The frozen backbone's force networks: rigidity, force bounds, minimum energy (Ipopt).
void add_network_options(CLI::App* sub, AnalyzeArgs& a) {
  const char* g = kForceNetworks;
  sub->add_flag("--rigidity", a.rigidity,
                "Also the backbone's degree of force indeterminacy h and its mechanisms k, "
                "from the rank of its equilibrium matrix (SuiteSparseQR; with friction, also "
                "with sliding contacts as one unknown each); see docs/analysis.md")
      ->group(g);
  sub->add_option("--force-bounds", a.force_bounds,
                  "Also the range of the normal force of K backbone contacts (spread over the "
                  "contact list) over every force network the frozen backbone admits: grain "
                  "balance, the cell's pressure on each axis, N >= 0, |T| <= mu N (Ipopt), each "
                  "bound with its certificate from weak duality (one to four solves a bound); "
                  "see docs/analysis.md")
      ->check(CLI::Range(1, 100000))->group(g);
  sub->add_flag("--min-energy", a.min_energy,
                "Also the minimum-elastic-energy force network of the frozen backbone (least "
                "complementary Hertz energy, linear tangential springs at the state's "
                "stiffness, over the same admissible set; Ipopt) and its distance to the "
                "state's own forces; see docs/analysis.md")
      ->group(g);
  sub->add_option("--min-energy-csv", a.min_energy_file,
                  "Write that network per backbone contact as CSV "
                  "(contact,i,j,N,N_min_energy,T,T_min_energy, forces in N); implies --min-energy")
      ->group(g);
  sub->add_flag("--bounds-log", a.bounds_log,
                "--force-bounds: also a line on stderr per Ipopt attempt (the cone's form, "
                "iterations, value, certificate, violation, seconds)")
      ->group(kDiagnostics);
}

void add_bond_order_options(CLI::App* sub, AnalyzeArgs& a) {
  sub->add_flag("--bond-order", a.bond_order,
                "Bond-orientational order (is the state partly crystallised?): global Q4, Q6 "
                "over the bonds closer than --bond-rcut (FCC 0.191, 0.575; random ~0), mean "
                "local q4, q6, and the fraction of crystal-like grains (ten Wolde-Frenkel: "
                "at least --crystal-bonds bonds whose q6 neighbourhoods match, d6 > "
                "--crystal-dot)")
      ->group(kBondOrder);
  sub->add_option("--bond-order-csv", a.bond_order_file,
                  "Write the bond order per grain as CSV (grain,q4,q6,neighbors,connections,"
                  "crystal); implies --bond-order")
      ->group(kBondOrder);
  add_fields(sub, a.bonds);
}

// The state's measures, and what the options asked for beyond them.
struct Analysis {
  Packing packing;
  ContactForces forces;
  StateReport report;
  Backbone backbone;
  ElasticEnergy energy;
  bool push = false, bond_order = false, min_energy = false;
  RattlerPushResult pushed;
  BondOrder bonds;
  RigidityReport rigidity;
  ForceBounds bounds;
  MinEnergyForces min_energy_forces;
};

void write_force_distribution(const AnalyzeArgs& a, const Analysis& s) {
  const ForceDistribution d = force_distribution(s.forces, s.backbone, a.pf);
  std::ofstream out = open_csv(a.pf_file);
  out << "f_center,density,count\n";
  for (const ForceHistogramBin& b : d.bins)
    out << b.f_center << ',' << b.density << ',' << b.count << '\n';
  close_csv(out, a.pf_file);
}

void write_pair_correlation(const AnalyzeArgs& a, const Analysis& s) {
  PairCorrelationOptions o = a.gr;
  o.phi0 = a.phi0;
  const PairCorrelation g = pair_correlation(s.packing, o);
  std::ofstream out = open_csv(a.gr_file);
  out << "r,r_star,g,count,cumulative\n";
  for (const PairCorrelationBin& b : g.bins)
    out << b.r << ',' << b.r_star << ',' << b.g << ',' << b.count << ',' << b.cumulative << '\n';
  close_csv(out, a.gr_file);
}

// z^I(h) of the state and z^II(h) of the state with its rattlers pushed.
void write_gap_coordination(const AnalyzeArgs& a, const Analysis& s) {
  GapCoordinationOptions o = a.zh;
  o.phi0 = a.phi0;
  const GapCoordination z1 = gap_coordination(s.packing, o), z2 = gap_coordination(s.pushed.packing, o);
  std::ofstream out = open_csv(a.zh_file);
  out << "h,zI,zII" << (o.phi0 > 0.0 ? ",h_star" : "") << '\n';
  for (std::size_t k = 0; k < z1.h.size(); ++k) {
    out << z1.h[k] << ',' << z1.z[k] << ',' << z2.z[k];
    if (o.phi0 > 0.0) out << ',' << z1.h_star[k];
    out << '\n';
  }
  close_csv(out, a.zh_file);
}

void write_bond_order(const AnalyzeArgs& a, const Analysis& s) {
  const BondOrder& bo = s.bonds;
  std::ofstream out = open_csv(a.bond_order_file);
  out << "grain,q4,q6,neighbors,connections,crystal\n";
  for (int i = 0; i < s.packing.size(); ++i)
    out << i << ',' << bo.q4[i] << ',' << bo.q6[i] << ',' << bo.neighbors[i] << ','
        << bo.connections[i] << ',' << int(bo.crystal[i]) << '\n';
  close_csv(out, a.bond_order_file);
}

// The bounds of the normal force of K backbone contacts spread over the contact list.
ForceBounds force_bounds_of(const AnalyzeArgs& a, const Analysis& s) {
  const std::vector<int> pick = spread_backbone_contacts(s.backbone, a.force_bounds);
  ForceBoundsOptions o;
  o.backbone = a.analysis.backbone;
  o.interrupted = interrupted;
  const bool attempts = a.bounds_log;
  if (!a.quiet || attempts)
    o.log = [attempts](const std::string& line) {
      if (attempts || line.rfind("force bounds:", 0) == 0) std::fprintf(stderr, "%s\n", line.c_str());
    };
  return contact_force_bounds(s.packing, s.forces, pick, o);
}

MinEnergyForces min_energy_of(const AnalyzeArgs& a, const Analysis& s) {
  MinEnergyForcesOptions o;
  o.backbone = a.analysis.backbone;
  o.interrupted = interrupted;
  MinEnergyForces me;
  if (!interrupted()) me = min_energy_forces(s.packing, s.forces, o);
  else me.interrupted = true;
  return me;
}

void write_min_energy(const AnalyzeArgs& a, const Analysis& s) {
  const MinEnergyForces& me = s.min_energy_forces;
  std::ofstream out = open_csv(a.min_energy_file);
  out << "contact,i,j,N,N_min_energy,T,T_min_energy\n";
  for (std::size_t q = 0; q < me.contact.size(); ++q) {
    const int c = me.contact[q];
    out << c << ',' << s.forces.i[c] << ',' << s.forces.j[c] << ',' << s.forces.normal_force[c]
        << ',' << me.normal[q] << ',' << s.forces.tangential[c].norm() << ','
        << me.tangential[q].norm() << '\n';
  }
  close_csv(out, a.min_energy_file);
}

// Everything the options ask for, tables written as they are computed.
Analysis analyze(const AnalyzeArgs& a) {
  Analysis s;
  s.packing = read_state(a.input);
  s.forces = compute_static_forces(s.packing);
  s.report = analyze_state(s.packing, s.forces, a.pressure, a.analysis);
  s.backbone = find_backbone(s.packing, s.forces, a.analysis.backbone);
  s.energy = elastic_energy(s.packing, s.forces, s.backbone);
  if (!a.pf_file.empty()) write_force_distribution(a, s);
  if (!a.gr_file.empty()) write_pair_correlation(a, s);
  s.push = !a.zh_file.empty() || !a.pushed_file.empty();
  if (s.push) {
    s.pushed = push_rattlers(s.packing, s.backbone, a.push);
    if (!a.pushed_file.empty()) write_state(s.pushed.packing, a.pushed_file);
    if (!a.zh_file.empty()) write_gap_coordination(a, s);
  }
  s.bond_order = a.bond_order || !a.bond_order_file.empty();
  if (s.bond_order) s.bonds = bond_order(s.packing, a.bonds);
  if (s.bond_order && !a.bond_order_file.empty()) write_bond_order(a, s);
  if (a.rigidity) {
    RigidityOptions o;
    o.backbone = a.analysis.backbone;
    s.rigidity = rigidity(s.packing, s.forces, o);
  }
  if (a.force_bounds > 0) s.bounds = force_bounds_of(a, s);
  s.min_energy = a.min_energy || !a.min_energy_file.empty();
  if (s.min_energy) s.min_energy_forces = min_energy_of(a, s);
  if (s.min_energy && !a.min_energy_file.empty()) write_min_energy(a, s);
  return s;
}

void print_json(const AnalyzeArgs& a, const Analysis& s, double wall) {
  nlohmann::json j = dem_result_json(s.report, nullptr, wall);
  j["w_tilde"] = s.energy.w_tilde;
  j["Z53_tilde"] = s.energy.Z53_tilde;
  if (s.push) {
    j["pushed_rattlers"] = s.pushed.n_rattlers;
    j["pushed_stable"] = s.pushed.n_stable;
    j["pushed_unsettled"] = s.pushed.n_unsettled;
  }
  if (s.bond_order) j["bond_order"] = bond_order_json(s.bonds);
  if (a.rigidity) j["rigidity"] = rigidity_json(s.rigidity);
  if (a.force_bounds > 0) j["force_bounds"] = force_bounds_json(s.bounds, s.forces);
  if (s.min_energy) j["min_energy"] = min_energy_json(s.min_energy_forces);
  std::cout << j.dump(2) << std::endl;
}

void print_rigidity(const RigidityReport& rig) {
  if (rig.grains == 0) {
    std::printf("rigidity: no backbone (every grain is a rattler)\n");
    return;
  }
  std::printf("rigidity: %d backbone grains, %d contacts (%d sliding); force "
              "indeterminacy h = %ld, mechanisms k = %ld (3 translations) of %ld unknowns "
              "and %ld degrees of freedom, rank %ld\n",
              rig.grains, rig.contacts, rig.sliding, rig.force_indeterminacy,
              rig.mechanisms, rig.unknowns, rig.dofs, rig.rank);
  if (rig.sliding > 0)
    std::printf("rigidity, sliding contacts as one unknown: h = %ld, k = %ld of %ld "
                "unknowns, rank %ld\n",
                rig.force_indeterminacy_sliding, rig.mechanisms_sliding,
                rig.unknowns_sliding, rig.rank_sliding);
}

void print_force_bounds(const ForceBounds& fb, const ContactForces& forces, int asked) {
  std::printf("force bounds (N / <N>, <N> = %.6g N, %.1f s): contact (i, j): N in [min, max]; "
              "certified: min >= ..., max <= ...\n",
              fb.mean_force, fb.seconds);
  const double m = fb.mean_force;
  for (const ContactForceBound& b : fb.bounds)
    std::printf("  %d (%d, %d): %.4f in [%.6f, %.6f]; certified: min >= %.6f, max <= %.6f%s\n",
                b.contact, forces.i[b.contact], forces.j[b.contact], b.actual / m,
                b.lower / m, b.upper / m, b.lower_certified / m, b.upper_certified / m,
                b.solved ? "" : "  (not closed: no admissible network reached the certified bound)");
  if (fb.interrupted)
    std::printf("  interrupted: %zu of %d contacts bounded\n", fb.bounds.size(), asked);
}

void print_text(const AnalyzeArgs& a, const Analysis& s, double wall) {
  print_result(s.report, nullptr, false, wall);
  std::printf("elastic energy: w~ = %.6g (E~ a^3 per grain), Z~(5/3) = %.6g, W_el = %.6g J\n",
              s.energy.w_tilde, s.energy.Z53_tilde, s.energy.W_el_joule);
  if (s.push)
    std::printf("rattlers pushed: %d, stable with 3 contacts: %d, unsettled: %d, "
                "rattler-rattler contacts: %d\n",
                s.pushed.n_rattlers, s.pushed.n_stable, s.pushed.n_unsettled,
                s.pushed.n_rattler_contacts);
  const BondOrder& bo = s.bonds;
  if (s.bond_order)
    std::printf("bond order (bonds < %.3g a, %.2f a grain): Q4 = %.4f, Q6 = %.4f (FCC 0.1909, "
                "0.5745; random ~0), mean q4 = %.4f, q6 = %.4f; crystal-like grains %d "
                "(%.2f %%)\n",
                bo.r_cut, bo.mean_neighbors, bo.Q4, bo.Q6, bo.mean_q4, bo.mean_q6,
                bo.crystal_like, 100.0 * bo.crystal_fraction);
  if (a.rigidity) print_rigidity(s.rigidity);
  if (a.force_bounds > 0) print_force_bounds(s.bounds, s.forces, a.force_bounds);
  const MinEnergyForces& me = s.min_energy_forces;
  if (s.min_energy)
    std::printf("minimum-energy forces (%zu contacts, %d iterations, %.1f s%s): W* = %.6g J "
                "against the state's %.6g J (ratio %.6f); |N* - N| / <N>: mean %.3g, rms "
                "%.3g, max %.3g; |T* - T| / <N>: mean %.3g; sliding %d (the state: %d)\n",
                me.contact.size(), me.iterations, me.seconds,
                me.solved ? "" : ", Ipopt did not converge", me.energy, me.actual_energy,
                me.actual_energy / me.energy, me.mean_abs_difference, me.rms_difference,
                me.max_abs_difference, me.mean_tangential_difference, me.sliding,
                me.actual_sliding);
}

}  // namespace

Command add_analyze(CLI::App& app) {
  auto args = std::make_shared<AnalyzeArgs>();
  CLI::App* sub = app.add_subcommand("analyze", kAnalyzeHelp);
  add_measure_options(sub, *args);
  add_distribution_options(sub, *args);
  add_network_options(sub, *args);
  add_bond_order_options(sub, *args);
  return [args]() {
    const auto t0 = std::chrono::steady_clock::now();
    const Analysis s = analyze(*args);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (args->json)
      print_json(*args, s, wall);
    else
      print_text(*args, s, wall);
    if (s.bounds.interrupted || s.min_energy_forces.interrupted || interrupted())
      return kExitInterrupted;
    return kExitOk;
  };
}

}  // namespace granpack::cli
