// granpack prepare: assemble an initial state by one of the paper's procedures.
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "io/json_file.hpp"
#include "io/state_io.hpp"
#include "preparation_record.hpp"
#include "progress.hpp"
#include "protocol/preparation.hpp"
#include "shared_options.hpp"

namespace granpack::cli {

namespace fs = std::filesystem;

namespace {
struct PrepareArgs {
  std::string protocol = "A", output;
  bool json = false, quiet = false;
  PreparationOptions prep;
};
// Everything that decides the prepared state: a resume needs the same.
nlohmann::json parameters(const PrepareArgs& a, const PreparationOptions& p) {
  const Material& m = p.gas.material;
  const DemOptions& d = p.dem;
  nlohmann::json j = {{"protocol", a.protocol}, {"n", p.gas.n}, {"seed", p.gas.seed},
          {"pressure", p.pressure}, {"phi0", p.gas.solid_fraction},
          {"gas_agitation", p.gas_agitation}, {"diameter", p.gas.diameter},
          {"polydispersity", p.gas.polydispersity}, {"young", m.young},
          {"poisson", m.poisson}, {"mu_d", m.friction}, {"mu0", p.friction_b},
          {"density", m.density}, {"damping", m.damping}, {"taps", p.vibration.taps},
          {"dilation", p.vibration.dilation}, {"agitation", p.vibration.agitation},
          {"agitation_time", p.vibration.agitation_time}, {"tap_mu", p.vibration.friction},
          {"imax", p.inertia_max}, {"tol_force", d.criteria.tol_force},
          {"tol_energy", d.criteria.tol_energy}, {"dt_fraction", d.time_step_fraction},
          {"skin", d.skin}, {"cell_mass", d.cell_mass_factor},
          {"cell_damping", d.cell_damping}};
  // Recorded only when not the default, so that records made before the option resume.
  if (d.criteria.mode != CriteriaMode::Strict) j["criteria"] = to_string(d.criteria.mode);
  if (p.vibration.agitation_friction >= 0.0) j["agitation_mu"] = p.vibration.agitation_friction;
  return j;
}

}  // namespace

Command add_prepare(CLI::App& app) {
  auto args = std::make_shared<PrepareArgs>();
  CLI::App* sub = app.add_subcommand(
      "prepare",
      "Assemble an isotropic equilibrium state (paper I, Table I): A = granular gas "
      "compressed with mu = 0; B = the same with mu0 = 0.02; C = 'vibration': an A state "
      "tapped (homogeneous dilation, random agitation, recompression with mu = 0.3); "
      "D = gas compressed with mu = 0.3. The state keeps its assembling mu (cycle --mu sets "
      "0.3). Writes OUT in every case; exits 3 if equilibrium was not reached.");
  sub->add_option("--protocol", args->protocol, "Preparation procedure: A, B, C or D")
      ->capture_default_str()->check(CLI::IsMember({"A", "B", "C", "D", "a", "b", "c", "d"}));
  sub->add_option("--n", args->prep.gas.n, "Number of grains")
      ->capture_default_str()->check(CLI::Range(2, 100000000));
  sub->add_option("--seed", args->prep.gas.seed, "Random seed of the gas")->capture_default_str();
  sub->add_option("--pressure,-p", args->prep.pressure, "Final pressure P, Pa")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--phi0", args->prep.gas.solid_fraction,
                  "Solid fraction of the initial gas, at rest: random sequential addition "
                  "below 0.38; from 0.38 to 0.55 RSA at 0.30 grown by hard-sphere Monte Carlo "
                  "(a dense random fluid)")
      ->capture_default_str()->check(CLI::Range(0.01, kMaxGasSolidFraction));
  sub->add_option("--gas-agitation", args->prep.gas_agitation,
                  "rms speed of the initial gas, in sqrt(a^3 P/m) (~ sqrt(P/rho)); 0: at rest")
      ->capture_default_str()->check(CLI::Range(0.0, 1e4));
  sub->add_option("--diameter", args->prep.gas.diameter, "Grain diameter a, m")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--polydispersity", args->prep.gas.polydispersity,
                  "Radii uniform in R(1 +- this); 0 = equal spheres as in the paper")
      ->capture_default_str()->check(CLI::Range(0.0, 0.9));
  Material& m = args->prep.gas.material;
  sub->add_option("--young", m.young, "Young modulus E, Pa")->capture_default_str();
  sub->add_option("--poisson", m.poisson, "Poisson ratio nu")->capture_default_str();
  sub->add_option("--mu", m.friction, "Friction coefficient of protocol D")->capture_default_str();
  sub->add_option("--mu0", args->prep.friction_b,
                  "Assembling friction coefficient of protocol B (paper: 0.02)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  VibrationOptions& v = args->prep.vibration;
  sub->add_option("--taps", v.taps,
                  "Protocol C: number of taps (dilation, agitation, recompression)")
      ->capture_default_str()->check(CLI::Range(1, 1000000));
  sub->add_option("--dilation", v.dilation,
                  "Protocol C: homogeneous dilation of each tap, relative increase of the "
                  "cell lengths and positions")
      ->capture_default_str()->check(CLI::Range(1e-9, 0.2));
  sub->add_option("--agitation", v.agitation,
                  "Protocol C: rms speed of the random velocities given after the dilation, "
                  "in sqrt(a^3 P/m) (~ sqrt(P/rho))")
      ->capture_default_str()->check(CLI::Range(0.0, 1e4));
  sub->add_option("--agitation-time", v.agitation_time,
                  "Protocol C: free agitation in the fixed dilated cell before the "
                  "recompression, in sqrt(m/(aP))")
      ->capture_default_str()->check(CLI::Range(0.0, 1e6));
  sub->add_option("--tap-mu", v.friction,
                  "Protocol C: friction coefficient during agitation and recompression "
                  "(the state's mu)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--agitation-mu", v.agitation_friction,
                  "Protocol C: friction coefficient during the free agitation "
                  "(--agitation-time) alone; default (negative): --tap-mu")
      ->check(CLI::Range(-1.0, 10.0));
  sub->add_option("--density", m.density, "Grain density, kg/m^3")->capture_default_str();
  sub->add_option("--damping", m.damping, "zeta, fraction of critical normal damping")
      ->capture_default_str();
  sub->add_option("-o,--output", args->output, "Output state file (.gps, .xyz, .data or .dump; only .gps keeps the contact history)")->required();
  sub->add_flag("--json", args->json, "Print the result as JSON");
  sub->add_flag("--quiet,-q", args->quiet, "No progress lines on stderr");
  add_dem_options(sub, args->prep.dem, 1e-2);
  sub->get_option("--imax")->description(
      "Bound on I = eps_dot sqrt(m/(aP)) while the gas is compressed and relaxed");

  add_checkpoint_option(sub, args->prep.dem);
  sub->footer(
      "An unfinished preparation (Ctrl-C, SIGTERM, a kill, a crash, --max-steps used up) keeps OUT and "
      "OUT.resume.json, written at the end and every --checkpoint-seconds: the same command "
      "run again resumes it from there. With other parameters it starts over.");

  const CLI::Option* phi0 = sub->get_option("--phi0");
  return [args, phi0]() {
    const auto t0 = std::chrono::steady_clock::now();
    PreparationOptions prep = args->prep;
    prep.protocol = protocol_from_string(args->protocol);
    prep.inertia_max = prep.dem.inertia_max;
    const PreparationFiles files{args->output, args->output, args->output + ".resume.json"};
    const std::string label = "prepare " + args->protocol;
    if (phi0->count() == 0) adopt_recorded_phi0(files.record, prep, label, args->quiet);
    const nlohmann::json params = parameters(*args, prep);
    const RecordCheck rc = check_record(files, params, prep, false, label, args->quiet);
    const PreparationResult r = run_recorded_preparation(
        prep, params, files, rc.resume ? &*rc.resume : nullptr, false, label, args->quiet);
    const StateReport rep = analyze_state(r.packing, prep.pressure, {}, &r.summary.residual);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    print_result(rep, &r.summary, args->json, wall);
    if (r.summary.termination == Termination::Interrupted) return kExitInterrupted;
    return r.summary.equilibrium() ? kExitOk : kExitNotConverged;
  };
}

}  // namespace granpack::cli
