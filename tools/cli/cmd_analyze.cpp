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
#include "io/state_io.hpp"
#include "model/errors.hpp"
#include "network/force_bounds.hpp"
#include "network/min_energy_forces.hpp"
#include "network/rigidity.hpp"
#include "progress.hpp"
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

Command add_analyze(CLI::App& app) {
  auto args = std::make_shared<AnalyzeArgs>();
  CLI::App* sub = app.add_subcommand(
      "analyze",
      "Measure a state: Phi, z, z*, x0 (rattlers), Z(2), M1, M2, w~ and Z~(5/3) "
      "(eqs. 12-13), stress and the equilibrium residuals of its elastic contact forces; "
      "optionally P(f), g(r), z^I(h) and z^II(h) as CSV tables.");
  sub->add_option("input", args->input, "State file (.gps native, .xyz extended XYZ, .data LAMMPS data, .dump LAMMPS dump)")
      ->required()->check(CLI::ExistingFile);
  sub->add_option("--pressure,-p", args->pressure,
                  "Reference P of the equilibrium test, Pa (default: the state's target "
                  "pressure, else its mean stress)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--tol-force", args->analysis.criteria.tol_force, "eps_F of the test")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--tol-energy", args->analysis.criteria.tol_energy, "eps_E of the test")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--force-threshold", args->analysis.backbone.relative_threshold,
                  "A contact carries force when N > this * <N> (backbone, z, z*, x0, Z(2), "
                  "M1, M2; 0 keeps every touching pair)")
      ->capture_default_str()->check(CLI::Range(0.0, 0.999999));
  sub->add_option("--min-contacts", args->analysis.backbone.min_contacts,
                  "k_min of the rattler rule: a backbone grain keeps at least this many "
                  "force-carrying contacts (0: 2 with friction, 4 without)")
      ->capture_default_str()->check(CLI::Range(0, 64));
  sub->add_flag("--json", args->json, "Print the result as JSON");
  sub->add_flag("--quiet,-q", args->quiet, "No progress lines on stderr (--force-bounds: one a contact)");
  sub->add_flag("--bounds-log", args->bounds_log,
                "--force-bounds: also a line on stderr per Ipopt attempt (the cone's form, "
                "iterations, value, certificate, violation, seconds)");
  sub->add_flag("--rigidity", args->rigidity,
                "Also the backbone's degree of force indeterminacy h and its mechanisms k, "
                "from the rank of its equilibrium matrix (SuiteSparseQR; with friction, also "
                "with sliding contacts as one unknown each); see docs/analysis.md");

  sub->add_option("--force-bounds", args->force_bounds,
                  "Also the range of the normal force of K backbone contacts (spread over the "
                  "contact list) over every force network the frozen backbone admits: grain "
                  "balance, the cell's pressure on each axis, N >= 0, |T| <= mu N (Ipopt), each "
                  "bound with its certificate from weak duality (one to four solves a bound); "
                  "see docs/analysis.md")
      ->check(CLI::Range(1, 100000));
  sub->add_flag("--min-energy", args->min_energy,
                "Also the minimum-elastic-energy force network of the frozen backbone (least "
                "complementary Hertz energy, linear tangential springs at the state's "
                "stiffness, over the same admissible set; Ipopt) and its distance to the "
                "state's own forces; see docs/analysis.md");
  sub->add_option("--min-energy-csv", args->min_energy_file,
                  "Write that network per backbone contact as CSV "
                  "(contact,i,j,N,N_min_energy,T,T_min_energy, forces in N); implies --min-energy");
  sub->add_option("--pf", args->pf_file,
                  "Write the normal force distribution P(f), f = N/<N> over the backbone "
                  "contacts, as CSV (f_center,density,count); density integrates to 1");
  sub->add_option("--pf-bin", args->pf.bin_width, "Bin width of P(f), in <N>")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--pf-max", args->pf.f_max, "Centre of the last P(f) bin, in <N>")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--gr", args->gr_file,
                  "Write the pair correlation g(r) of the centres as CSV "
                  "(r,r_star,g,count,cumulative), r in mean diameters a");
  sub->add_option("--gr-rmax", args->gr.r_max,
                  "Largest r of g(r), in a (must be < half the shortest cell length)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--gr-dr", args->gr.bin_width, "Bin width of g(r), in a")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--phi0", args->phi0,
                  "Phi0 of the rescalings r* = r (Phi/Phi0)^(1/3) (--gr) and "
                  "h* = (Phi/Phi0)^(1/3) (a + h) - a (--zh, adds an h_star column); "
                  "default: no rescaling")
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--zh", args->zh_file,
                  "Write the gap-dependent coordination numbers as CSV (h,zI,zII[,h_star]), "
                  "h in a; zII after pushing the rattlers against the backbone");
  sub->add_option("--zh-max", args->zh.h_max, "Largest gap h of z(h), in a")
      ->capture_default_str()->check(CLI::Range(1e-9, 10.0));
  sub->add_option("--zh-step", args->zh.h_step, "Grid step of z(h), in a")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--push-rattlers", args->pushed_file,
                  "Write the state with every rattler pushed against the backbone in a random "
                  "direction (the z^II configuration) to this state file");
  sub->add_option("--push-seed", args->push.seed, "Seed of the random push directions")
      ->capture_default_str();
  sub->add_flag("--bond-order", args->bond_order,
                "Bond-orientational order (is the state partly crystallised?): global Q4, Q6 "
                "over the bonds closer than --bond-rcut (FCC 0.191, 0.575; random ~0), mean "
                "local q4, q6, and the fraction of crystal-like grains (ten Wolde-Frenkel: "
                "at least --crystal-bonds bonds whose q6 neighbourhoods match, d6 > "
                "--crystal-dot)");
  sub->add_option("--bond-order-csv", args->bond_order_file,
                  "Write the bond order per grain as CSV (grain,q4,q6,neighbors,connections,"
                  "crystal); implies --bond-order");
  sub->add_option("--bond-rcut", args->bonds.r_cut,
                  "Bond cutoff of --bond-order, centre distance in a (1.3 keeps an FCC's second "
                  "shell out down to 100 MPa)")
      ->capture_default_str()->check(CLI::Range(1e-9, 3.0));
  sub->add_option("--crystal-dot", args->bonds.dot_threshold,
                  "Normalised q6 product above which a bond joins matching neighbourhoods")
      ->capture_default_str()->check(CLI::Range(-0.999999, 0.999999));
  sub->add_option("--crystal-bonds", args->bonds.min_connections,
                  "Matching bonds that make a grain crystal-like")
      ->capture_default_str()->check(CLI::Range(1, 100));

  return [args]() {
    const auto t0 = std::chrono::steady_clock::now();
    const Packing p = read_state(args->input);
    const ContactForces forces = compute_static_forces(p);
    const StateReport r = analyze_state(p, forces, args->pressure, args->analysis);
    const Backbone backbone = find_backbone(p, forces, args->analysis.backbone);
    const ElasticEnergy energy = elastic_energy(p, forces, backbone);

    if (!args->pf_file.empty()) {
      const ForceDistribution d = force_distribution(forces, backbone, args->pf);
      std::ofstream out = open_csv(args->pf_file);
      out << "f_center,density,count\n";
      for (const ForceHistogramBin& b : d.bins)
        out << b.f_center << ',' << b.density << ',' << b.count << '\n';
      close_csv(out, args->pf_file);
    }
    if (!args->gr_file.empty()) {
      PairCorrelationOptions o = args->gr;
      o.phi0 = args->phi0;
      const PairCorrelation g = pair_correlation(p, o);
      std::ofstream out = open_csv(args->gr_file);
      out << "r,r_star,g,count,cumulative\n";
      for (const PairCorrelationBin& b : g.bins)
        out << b.r << ',' << b.r_star << ',' << b.g << ',' << b.count << ',' << b.cumulative << '\n';
      close_csv(out, args->gr_file);
    }
    RattlerPushResult pushed;
    const bool push = !args->zh_file.empty() || !args->pushed_file.empty();
    if (push) {
      pushed = push_rattlers(p, backbone, args->push);
      if (!args->pushed_file.empty()) write_state(pushed.packing, args->pushed_file);
      if (!args->zh_file.empty()) {
        GapCoordinationOptions o = args->zh;
        o.phi0 = args->phi0;
        const GapCoordination z1 = gap_coordination(p, o), z2 = gap_coordination(pushed.packing, o);
        std::ofstream out = open_csv(args->zh_file);
        out << "h,zI,zII" << (o.phi0 > 0.0 ? ",h_star" : "") << '\n';
        for (std::size_t k = 0; k < z1.h.size(); ++k) {
          out << z1.h[k] << ',' << z1.z[k] << ',' << z2.z[k];
          if (o.phi0 > 0.0) out << ',' << z1.h_star[k];
          out << '\n';
        }
        close_csv(out, args->zh_file);
      }
    }

    BondOrder bo;
    const bool bond_order_wanted = args->bond_order || !args->bond_order_file.empty();
    if (bond_order_wanted) {
      bo = bond_order(p, args->bonds);
      if (!args->bond_order_file.empty()) {
        std::ofstream out = open_csv(args->bond_order_file);
        out << "grain,q4,q6,neighbors,connections,crystal\n";
        for (int i = 0; i < p.size(); ++i)
          out << i << ',' << bo.q4[i] << ',' << bo.q6[i] << ',' << bo.neighbors[i] << ','
              << bo.connections[i] << ',' << int(bo.crystal[i]) << '\n';
        close_csv(out, args->bond_order_file);
      }
    }
    RigidityReport rig;
    if (args->rigidity) {
      RigidityOptions o;
      o.backbone = args->analysis.backbone;
      rig = rigidity(p, forces, o);
    }
    ForceBounds fb;
    if (args->force_bounds > 0) {
      std::vector<int> rows;
      for (std::size_t c = 0; c < forces.size(); ++c)
        if (backbone.contact_active[c]) rows.push_back(static_cast<int>(c));
      std::vector<int> pick;
      const std::size_t k = std::min<std::size_t>(rows.size(), args->force_bounds);
      for (std::size_t q = 0; q < k; ++q) pick.push_back(rows[q * rows.size() / k]);
      ForceBoundsOptions o;
      o.backbone = args->analysis.backbone;
      o.interrupted = interrupted;
      const bool attempts = args->bounds_log;
      if (!args->quiet || attempts)
        o.log = [attempts](const std::string& line) {
          if (attempts || line.rfind("force bounds:", 0) == 0) std::fprintf(stderr, "%s\n", line.c_str());
        };
      fb = contact_force_bounds(p, forces, pick, o);
    }
    MinEnergyForces me;
    const bool min_energy = args->min_energy || !args->min_energy_file.empty();
    if (min_energy) {
      MinEnergyForcesOptions o;
      o.backbone = args->analysis.backbone;
      o.interrupted = interrupted;
      if (!interrupted()) me = min_energy_forces(p, forces, o);
      else me.interrupted = true;
      if (!args->min_energy_file.empty()) {
        std::ofstream out = open_csv(args->min_energy_file);
        out << "contact,i,j,N,N_min_energy,T,T_min_energy\n";
        for (std::size_t q = 0; q < me.contact.size(); ++q) {
          const int c = me.contact[q];
          out << c << ',' << forces.i[c] << ',' << forces.j[c] << ',' << forces.normal_force[c]
              << ',' << me.normal[q] << ',' << forces.tangential[c].norm() << ','
              << me.tangential[q].norm() << '\n';
        }
        close_csv(out, args->min_energy_file);
      }
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (args->json) {
      nlohmann::json j = to_json(r);
      j["steps"] = 0;
      j["wall_seconds"] = wall;
      j["w_tilde"] = energy.w_tilde;
      j["Z53_tilde"] = energy.Z53_tilde;
      if (push) {
        j["pushed_rattlers"] = pushed.n_rattlers;
        j["pushed_stable"] = pushed.n_stable;
        j["pushed_unsettled"] = pushed.n_unsettled;
      }
      if (bond_order_wanted)
        j["bond_order"] = {{"r_cut", bo.r_cut},
                           {"bonds", bo.bonds},
                           {"mean_neighbors", bo.mean_neighbors},
                           {"Q4", bo.Q4},
                           {"Q6", bo.Q6},
                           {"mean_q4", bo.mean_q4},
                           {"mean_q6", bo.mean_q6},
                           {"crystal_like", bo.crystal_like},
                           {"crystal_fraction", bo.crystal_fraction}};
      if (args->rigidity) {
        j["rigidity"] = {{"grains", rig.grains},
                         {"contacts", rig.contacts},
                         {"sliding", rig.sliding},
                         {"unknowns", rig.unknowns},
                         {"dofs", rig.dofs},
                         {"rank", rig.rank},
                         {"force_indeterminacy", rig.force_indeterminacy},
                         {"mechanisms", rig.mechanisms},
                         {"unknowns_sliding", rig.unknowns_sliding},
                         {"rank_sliding", rig.rank_sliding},
                         {"force_indeterminacy_sliding", rig.force_indeterminacy_sliding},
                         {"mechanisms_sliding", rig.mechanisms_sliding},
                         {"seconds", rig.seconds}};
      }
      if (args->force_bounds > 0) {
        nlohmann::json list = nlohmann::json::array();
        for (const ContactForceBound& b : fb.bounds)
          list.push_back({{"contact", b.contact}, {"i", forces.i[b.contact]},
                          {"j", forces.j[b.contact]}, {"N", b.actual}, {"N_min", b.lower},
                          {"N_max", b.upper}, {"N_min_certified", b.lower_certified},
                          {"N_max_certified", b.upper_certified}, {"solved", b.solved}});
        j["force_bounds"] = {{"mean_force", fb.mean_force}, {"pressure", fb.pressure},
                             {"seconds", fb.seconds}, {"interrupted", fb.interrupted},
                             {"contacts", list}};
      }
      if (min_energy)
        j["min_energy"] = {{"energy", me.energy},
                           {"actual_energy", me.actual_energy},
                           {"mean_force", me.mean_force},
                           {"pressure", me.pressure},
                           {"mean_abs_difference", me.mean_abs_difference},
                           {"rms_difference", me.rms_difference},
                           {"max_abs_difference", me.max_abs_difference},
                           {"mean_tangential_difference", me.mean_tangential_difference},
                           {"sliding", me.sliding},
                           {"actual_sliding", me.actual_sliding},
                           {"contacts", me.contact.size()},
                           {"equality_residual", me.equality_residual},
                           {"solved", me.solved},
                           {"interrupted", me.interrupted},
                           {"iterations", me.iterations},
                           {"seconds", me.seconds}};
      std::cout << j.dump(2) << std::endl;
    } else {
      print_result(r, nullptr, false, wall);
      std::printf("elastic energy: w~ = %.6g (E~ a^3 per grain), Z~(5/3) = %.6g, W_el = %.6g J\n",
                  energy.w_tilde, energy.Z53_tilde, energy.W_el_joule);
      if (push)
        std::printf("rattlers pushed: %d, stable with 3 contacts: %d, unsettled: %d, "
                    "rattler-rattler contacts: %d\n",
                    pushed.n_rattlers, pushed.n_stable, pushed.n_unsettled,
                    pushed.n_rattler_contacts);
      if (bond_order_wanted)
        std::printf("bond order (bonds < %.3g a, %.2f a grain): Q4 = %.4f, Q6 = %.4f (FCC 0.1909, "
                    "0.5745; random ~0), mean q4 = %.4f, q6 = %.4f; crystal-like grains %d "
                    "(%.2f %%)\n",
                    bo.r_cut, bo.mean_neighbors, bo.Q4, bo.Q6, bo.mean_q4, bo.mean_q6,
                    bo.crystal_like, 100.0 * bo.crystal_fraction);
      if (args->rigidity && rig.grains == 0) {
        std::printf("rigidity: no backbone (every grain is a rattler)\n");
      } else if (args->rigidity) {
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
      if (args->force_bounds > 0) {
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
          std::printf("  interrupted: %zu of %d contacts bounded\n", fb.bounds.size(), args->force_bounds);
      }
      if (min_energy)
        std::printf("minimum-energy forces (%zu contacts, %d iterations, %.1f s%s): W* = %.6g J "
                    "against the state's %.6g J (ratio %.6f); |N* - N| / <N>: mean %.3g, rms "
                    "%.3g, max %.3g; |T* - T| / <N>: mean %.3g; sliding %d (the state: %d)\n",
                    me.contact.size(), me.iterations, me.seconds,
                    me.solved ? "" : ", Ipopt did not converge", me.energy, me.actual_energy,
                    me.actual_energy / me.energy, me.mean_abs_difference, me.rms_difference,
                    me.max_abs_difference, me.mean_tangential_difference, me.sliding,
                    me.actual_sliding);
    }
    if (fb.interrupted || me.interrupted || interrupted()) return kExitInterrupted;
    return kExitOk;
  };
}

}  // namespace granpack::cli
