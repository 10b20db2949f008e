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
  std::string output;
  bool json = false, quiet = false;
  PreparationOptions prep;
};

constexpr const char* kPrepareHelp =
    "Assemble an isotropic equilibrium state (paper I, Table I): A = granular gas "
    "compressed with mu = 0; B = the same with mu0 = 0.02; C = 'vibration': an A state "
    "tapped (homogeneous dilation, random agitation, recompression with mu = 0.3); "
    "D = gas compressed with mu = 0.3. The state keeps its assembling mu (cycle --mu sets "
    "0.3). Writes OUT in every case; exits 3 if equilibrium was not reached.";

// The procedure, the gas and P first, then OUT; then the preparation's tuning, the
// material, protocol C's taps and DEM.
void add_prepare_options(CLI::App* sub, PrepareArgs& a) {
  add_fields(sub, a.prep);
  sub->add_option("-o,--output", a.output, "Output state file (.gps, .xyz, .data or .dump; "
                  "only .gps keeps the contact history)")->required();
  sub->add_flag("--json", a.json, "Print the result as JSON");
  sub->add_flag("--quiet,-q", a.quiet, "No progress lines on stderr");
  add_dem_options(sub, a.prep.dem, a.prep.inertia_max, {"imax", "imax_contraction"});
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
    const PreparationFiles files{args->output, args->output, args->output + ".resume.json"};
    const DirectoryLock lock(args->output + ".lock", "prepare", true);  // held to the end
    const std::string label = "prepare " + to_string(prep.protocol);
    if (phi0->count() == 0) adopt_recorded_phi0(files.record, prep, label, args->quiet);
    const nlohmann::json params = preparation_parameters(prep);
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
