// granpack prepare: assemble an initial state by one of the paper's procedures.
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "io/directory_lock.hpp"
#include "field_options.hpp"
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

constexpr const char* kPrepareHelp =
    "Assemble an isotropic equilibrium state (paper I, Table I): A = granular gas "
    "compressed with mu = 0; B = the same with mu0 = 0.02; C = 'vibration': an A state "
    "tapped (homogeneous dilation, random agitation, recompression with mu = 0.3); "
    "D = gas compressed with mu = 0.3. The state keeps its assembling mu (cycle --mu sets "
    "0.3). Writes OUT in every case; exits 3 if equilibrium was not reached.";

// The procedure, the gas, P and OUT first; then the material, protocol C's taps and DEM.
void add_prepare_options(CLI::App* sub, PrepareArgs& a) {
  sub->add_option("--protocol", a.protocol, "Preparation procedure: A, B, C or D")
      ->capture_default_str()->check(CLI::IsMember({"A", "B", "C", "D", "a", "b", "c", "d"}));
  add_fields(sub, a.prep.gas);  // --n, --seed, --phi0, --diameter, --polydispersity
  sub->add_option("--pressure,-p", a.prep.pressure, "Final pressure P, Pa")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("-o,--output", a.output, "Output state file (.gps, .xyz, .data or .dump; "
                  "only .gps keeps the contact history)")->required();
  sub->add_flag("--json", a.json, "Print the result as JSON");
  sub->add_flag("--quiet,-q", a.quiet, "No progress lines on stderr");
  sub->add_option("--mu0", a.prep.friction_b,
                  "Assembling friction coefficient of protocol B (paper: 0.02)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  Material& m = a.prep.gas.material;
  const char* g = "Material";
  sub->add_option("--mu", m.friction, "Friction coefficient of protocol D")->capture_default_str()->group(g);
  sub->add_option("--young", m.young, "Young modulus E, Pa")->capture_default_str()->group(g);
  sub->add_option("--poisson", m.poisson, "Poisson ratio nu")->capture_default_str()->group(g);
  sub->add_option("--density", m.density, "Grain density, kg/m^3")->capture_default_str()->group(g);
  sub->add_option("--damping", m.damping, "zeta, fraction of critical normal damping")
      ->capture_default_str()->group(g);
  sub->add_option("--gas-agitation", a.prep.gas_agitation,
                  "rms speed of the initial gas, in sqrt(a^3 P/m) (~ sqrt(P/rho)); 0: at rest")
      ->capture_default_str()->check(CLI::Range(0.0, 1e4))->group(kPreparation);
  add_fields(sub, a.prep.vibration);  // protocol C
  add_dem_options(sub, a.prep.dem, 1e-2, {"imax_contraction"});
  sub->get_option("--imax")->description(
      "Bound on I = eps_dot sqrt(m/(aP)) while the gas is compressed and relaxed");
  add_checkpoint_option(sub, a.prep.dem);
  sub->footer(
      "An unfinished preparation (Ctrl-C, SIGTERM, a kill, a crash, --max-steps used up) keeps OUT and "
      "OUT.resume.json, written at the end and every --checkpoint-seconds: the same command "
      "run again resumes it from there. With other parameters it starts over.");
}

}  // namespace

Command add_prepare(CLI::App& app) {
  auto args = std::make_shared<PrepareArgs>();
  CLI::App* sub = app.add_subcommand("prepare", kPrepareHelp);
  add_prepare_options(sub, *args);
  const CLI::Option* phi0 = sub->get_option("--phi0");
  return [args, phi0]() {
    const auto t0 = std::chrono::steady_clock::now();
    PreparationOptions prep = args->prep;
    prep.protocol = protocol_from_string(args->protocol);
    prep.inertia_max = prep.dem.inertia_max;
    const PreparationFiles files{args->output, args->output, args->output + ".resume.json"};
    const DirectoryLock lock(args->output + ".lock", "prepare", true);  // held to the end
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
