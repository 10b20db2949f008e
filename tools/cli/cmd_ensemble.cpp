// granpack ensemble / aggregate: K samples of one series (prepare + pressure cycle each,
// seed = base seed + K), run in parallel worker processes or one at a time by a batch
// scheduler (--sample K), and their mean and standard deviation per level.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <thread>

#include "commands.hpp"
#include "io/json_file.hpp"
#include "io/state_io.hpp"
#include "model/errors.hpp"
#include "progress.hpp"
#include "protocol/cycle_run.hpp"
#include "protocol/ensemble.hpp"
#include "protocol/preparation.hpp"
#include "preparation_record.hpp"
#include "shared_options.hpp"

extern char** environ;

namespace granpack::cli {

namespace fs = std::filesystem;

namespace {

struct EnsembleArgs {
  std::string out, protocol = "A", solver = "dem";
  int samples = 5, sample = -1, jobs = 0;
  bool aggregate_only = false, quiet = false;
  PreparationOptions prep;
  CycleOptions cycle;
  QuasistaticArgs quasistatic;
  double prep_imax = 1e-2;
};

// The parameters of a prepared state; a sample folder prepared with others is refused.
nlohmann::json prepare_parameters(const EnsembleArgs& a, std::uint64_t seed) {
  const PreparationOptions& p = a.prep;
  const DemOptions& d = a.cycle.dem;
  nlohmann::json j = {{"protocol", a.protocol},        {"n", p.gas.n},
          {"seed", seed},                  {"pressure", p.pressure},
          {"phi0", p.gas.solid_fraction},  {"diameter", p.gas.diameter},
          {"mu_d", p.gas.material.friction}, {"mu0", p.friction_b},
          {"taps", p.vibration.taps},      {"dilation", p.vibration.dilation},
          {"agitation", p.vibration.agitation},
          {"agitation_time", p.vibration.agitation_time},
          {"tap_mu", p.vibration.friction}, {"imax", a.prep_imax},
          {"tol_force", d.criteria.tol_force}, {"tol_energy", d.criteria.tol_energy},
          {"dt_fraction", d.time_step_fraction}};
  // Recorded only when not the default, so that records made before the option resume.
  if (d.criteria.mode != CriteriaMode::Strict) j["criteria"] = to_string(d.criteria.mode);
  if (p.vibration.agitation_friction >= 0.0) j["agitation_mu"] = p.vibration.agitation_friction;
  return j;
}

// Prepare (unless done) and cycle sample K in this process.
int run_sample(const EnsembleArgs& a, int k) {
  const fs::path dir = fs::path(a.out) / sample_dir_name(k);
  fs::create_directories(dir);
  const std::uint64_t seed = a.prep.gas.seed + static_cast<std::uint64_t>(k);
  const nlohmann::json params = prepare_parameters(a, seed);
  const PreparationFiles files{dir / "initial.gps", dir / "initial-unfinished.gps",
                               dir / "prepare.json"};
  const std::string label = sample_dir_name(k) + " prepare " + a.protocol;
  PreparationOptions prep = a.prep;
  prep.protocol = protocol_from_string(a.protocol);
  prep.gas.seed = seed;
  prep.inertia_max = a.prep_imax;
  prep.dem = a.cycle.dem;
  const RecordCheck rc = check_record(files, params, prep, true, label, a.quiet);
  if (!rc.converged) {
    const PreparationResult r = run_recorded_preparation(
        prep, params, files, rc.resume ? &*rc.resume : nullptr, true, label, a.quiet);
    if (!r.summary.equilibrium()) {
      std::fprintf(stderr, "%s: preparation: %s\n", dir.c_str(), r.summary.message.c_str());
      return r.summary.termination == Termination::Interrupted ? kExitInterrupted
                                                               : kExitNotConverged;
    }
    std::error_code ec;
    fs::remove(files.unfinished, ec);
  }

  CycleRunOptions run;
  run.input = files.state.string();
  run.out_dir = dir.string();
  run.cycle = a.cycle;
  run.cycle.solver = solver_kind_from_string(a.solver);
  apply_quasistatic_args(a.quasistatic, run.cycle.newton, run.cycle.minimize);
  auto printer = std::make_shared<std::unique_ptr<ProgressPrinter>>();
  const bool quiet = a.quiet;
  run.on_level_start = [printer, quiet, k](const CycleLevel& l, int n) {
    char label[128];
    std::snprintf(label, sizeof label, "sample-%d level %d/%d %s P %.4g Pa:", k, l.index, n - 1,
                  to_string(l.branch).c_str(), l.pressure);
    printer->reset();
    *printer = std::make_unique<ProgressPrinter>(quiet, label);
  };
  run.on_level_done = [printer](const CycleRow&, const std::string&, int) { printer->reset(); };
  attach_progress(run.cycle.dem, printer);
  const CycleRunResult r = run_cycle(run);
  printer->reset();
  std::printf("%s: %s (%s), %d of %d levels\n", dir.c_str(), to_string(r.termination).c_str(),
              r.message.c_str(), r.levels_done, r.levels_total);
  if (r.termination == Termination::Converged) return kExitOk;
  if (r.termination == Termination::Interrupted) return kExitInterrupted;
  return kExitNotConverged;
}

// Without --phi0, the gas fraction the directory's first prepared sample recorded (the
// default changed from 0.35 to 0.45; every sample of a directory shares one gas).
void adopt_sample_phi0(EnsembleArgs& a) {
  for (int k = 0; k < a.samples || k <= a.sample; ++k) {
    const fs::path record = fs::path(a.out) / sample_dir_name(k) / "prepare.json";
    if (!fs::exists(record)) continue;
    adopt_recorded_phi0(record, a.prep, "ensemble", a.quiet);
    return;
  }
}

int cores() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

// Worker processes at a time, and the DEM threads of each (--threads 0: the cores shared
// among the workers that run at once).
int worker_jobs(const EnsembleArgs& a) { return a.jobs > 0 ? a.jobs : cores(); }
int worker_threads(const EnsembleArgs& a) {
  if (a.cycle.dem.threads > 0) return a.cycle.dem.threads;
  return std::max(1, cores() / std::max(1, std::min(worker_jobs(a), a.samples)));
}

// The command line of one worker: this ensemble with --sample k.
std::vector<std::string> worker_args(const EnsembleArgs& a, int k) {
  const PreparationOptions& p = a.prep;
  const CycleOptions& c = a.cycle;
  const DemOptions& d = c.dem;
  const auto x = exact_number;
  std::vector<std::string> v = {
      "granpack", "ensemble", "--out", a.out, "--sample", std::to_string(k),
      "--protocol", a.protocol, "--n", std::to_string(p.gas.n),
      "--seed", std::to_string(p.gas.seed), "--pressure", x(p.pressure),
      "--phi0", x(p.gas.solid_fraction), "--diameter", x(p.gas.diameter),
      "--mu-d", x(p.gas.material.friction), "--mu0", x(p.friction_b),
      "--taps", std::to_string(p.vibration.taps), "--dilation", x(p.vibration.dilation),
      "--agitation", x(p.vibration.agitation),
      "--agitation-time", x(p.vibration.agitation_time),
      "--tap-mu", x(p.vibration.friction),
      "--agitation-mu", x(p.vibration.agitation_friction), "--prep-imax", x(a.prep_imax),
      "--pmax", x(c.max_pressure), "--factor", x(c.factor),
      "--imax-up", x(c.inertia_up), "--imax-down", x(c.inertia_down),
      "--imax-down-contraction", x(c.inertia_down_contraction),
      "--mu", x(c.friction), "--solver", a.solver,
      "--tol-force", x(d.criteria.tol_force), "--tol-energy", x(d.criteria.tol_energy),
      "--criteria", to_string(d.criteria.mode),
      "--max-steps", std::to_string(d.max_steps), "--dt-fraction", x(d.time_step_fraction),
      "--skin", x(d.skin), "--cell-mass", x(d.cell_mass_factor),
      "--cell-damping", x(d.cell_damping), "--checkpoint-seconds", x(d.checkpoint_seconds),
      "--threads", std::to_string(worker_threads(a))};
  for (std::string& w : quasistatic_words(c.newton, c.automatic, c.minimize, a.quasistatic))
    v.push_back(std::move(w));
  if (a.quiet) v.push_back("--quiet");
  return v;
}

// Spawns one worker per sample, at most `jobs` at a time, each logging to
// DIR/sample-K/log.txt. Returns the worst exit status.
int run_workers(const EnsembleArgs& a) {
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  const int jobs = worker_jobs(a);
  std::map<pid_t, int> running;  // pid -> sample
  std::map<int, int> status;     // sample -> exit status
  int next = 0;
  bool forwarded = false;
  while (next < a.samples || !running.empty()) {
    while (!interrupted() && next < a.samples && static_cast<int>(running.size()) < jobs) {
      const int k = next++;
      const fs::path dir = fs::path(a.out) / sample_dir_name(k);
      fs::create_directories(dir);
      const std::string log = (dir / "log.txt").string();
      std::vector<std::string> args = worker_args(a, k);
      std::vector<char*> argv;
      for (auto& s : args) argv.push_back(s.data());
      argv.push_back(nullptr);
      posix_spawn_file_actions_t fa;
      posix_spawn_file_actions_init(&fa);
      posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      posix_spawn_file_actions_adddup2(&fa, 1, 2);
      pid_t pid = 0;
      const int err = posix_spawn(&pid, self.c_str(), &fa, nullptr, argv.data(), environ);
      posix_spawn_file_actions_destroy(&fa);
      if (err != 0) {
        std::fprintf(stderr, "ensemble: cannot start sample %d: %s\n", k, std::strerror(err));
        status[k] = kExitError;
        continue;
      }
      running[pid] = k;
      if (!a.quiet) std::fprintf(stderr, "ensemble: sample %d started (log %s)\n", k, log.c_str());
    }
    if (interrupted() && !forwarded) {
      for (const auto& [pid, k] : running) kill(pid, SIGINT);  // only the workers we started
      forwarded = true;
    }
    int st = 0;
    const pid_t pid = waitpid(-1, &st, WNOHANG);
    if (pid > 0 && running.count(pid)) {
      const int k = running[pid];
      running.erase(pid);
      status[k] = WIFEXITED(st) ? WEXITSTATUS(st) : kExitError;
      if (!a.quiet)
        std::fprintf(stderr, "ensemble: sample %d finished, exit %d\n", k, status[k]);
      continue;
    }
    if (next >= a.samples || interrupted() || static_cast<int>(running.size()) >= jobs)
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  int worst = kExitOk;
  for (const auto& [k, s] : status) {
    if (s == kExitError) worst = kExitError;
    else if (s == kExitNotConverged && worst != kExitError) worst = kExitNotConverged;
    else if (s == kExitInterrupted && worst == kExitOk) worst = kExitInterrupted;
  }
  if (interrupted() && worst == kExitOk) worst = kExitInterrupted;
  return worst;
}

void print_aggregate(const std::string& dir) {
  const EnsembleAggregate g = aggregate_ensemble(dir);
  std::printf("aggregate: %zu samples with a cycle table (%zu complete), %d prepared; "
              "%d levels -> %s/mean.csv, %s/prepare-mean.csv\n",
              g.samples.size(), g.complete.size(), g.prepared, g.levels, dir.c_str(),
              dir.c_str());
}

}  // namespace

Command add_ensemble(CLI::App& app) {
  auto args = std::make_shared<EnsembleArgs>();
  EnsembleArgs& a = *args;
  CLI::App* sub = app.add_subcommand(
      "ensemble",
      "K samples of one series: for each sample K (seed = --seed + K), prepare a state "
      "(DIR/sample-K/initial.gps) and run its pressure cycle (DIR/sample-K/cycle.csv, as "
      "granpack cycle). Without --sample, runs the samples in parallel worker processes "
      "(--jobs) and then aggregates (DIR/mean.csv: mean and standard deviation per level, "
      "DIR/prepare-mean.csv: the prepared states, as in Table I). With --sample K, runs "
      "that sample only, in this process (for batch schedulers); `granpack aggregate DIR` "
      "then collects. Interrupted and run again, every sample resumes.");
  sub->add_option("--out,-o", a.out, "Ensemble directory DIR")->required();
  sub->add_option("--samples", a.samples, "Number of samples K = 0 .. samples-1")
      ->capture_default_str()->check(CLI::Range(1, 100000));
  sub->add_option("--sample", a.sample, "Run only sample K, in this process")
      ->check(CLI::Range(0, 100000000));
  sub->add_option("--jobs,-j", a.jobs, "Worker processes at a time (default: the cores)")
      ->check(CLI::Range(1, 4096));
  sub->add_flag("--aggregate", a.aggregate_only, "Only aggregate the samples present in DIR");
  sub->add_flag("--quiet,-q", a.quiet, "No progress lines");
  sub->add_option("--protocol", a.protocol, "Preparation procedure A, B, C or D (A0: A, --mu 0)")
      ->capture_default_str()->check(CLI::IsMember({"A", "B", "C", "D", "a", "b", "c", "d"}));
  sub->add_option("--n", a.prep.gas.n, "Number of grains per sample")
      ->capture_default_str()->check(CLI::Range(2, 100000000));
  sub->add_option("--seed", a.prep.gas.seed, "Base seed; sample K uses seed + K")
      ->capture_default_str();
  sub->add_option("--pressure,-p", a.prep.pressure,
                  "Preparation pressure = P0 of the cycle, Pa (paper: 1e4 for A and C, 1e3 "
                  "for B and D)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--phi0", a.prep.gas.solid_fraction,
                  "Solid fraction of the initial gas (as prepare --phi0: RSA below 0.38, "
                  "Monte Carlo growth up to 0.55)")
      ->capture_default_str()->check(CLI::Range(0.01, kMaxGasSolidFraction));
  sub->add_option("--diameter", a.prep.gas.diameter, "Grain diameter a, m")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--mu-d", a.prep.gas.material.friction,
                  "Assembling friction coefficient of protocol D")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--mu0", a.prep.friction_b, "Assembling friction coefficient of protocol B")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  VibrationOptions& v = a.prep.vibration;
  sub->add_option("--taps", v.taps, "Protocol C: number of taps")
      ->capture_default_str()->check(CLI::Range(1, 1000000));
  sub->add_option("--dilation", v.dilation, "Protocol C: homogeneous dilation of each tap")
      ->capture_default_str()->check(CLI::Range(1e-9, 0.2));
  sub->add_option("--agitation", v.agitation, "Protocol C: rms agitation speed, in sqrt(a^3 P/m) (~ sqrt(P/rho))")
      ->capture_default_str()->check(CLI::Range(0.0, 1e4));
  sub->add_option("--agitation-time", v.agitation_time,
                  "Protocol C: free agitation time before recompression, in sqrt(m/(aP))")
      ->capture_default_str()->check(CLI::Range(0.0, 1e6));
  sub->add_option("--tap-mu", v.friction, "Protocol C: friction during agitation and recompression")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--agitation-mu", v.agitation_friction,
                  "Protocol C: friction coefficient during the free agitation "
                  "(--agitation-time) alone; default (negative): --tap-mu")
      ->check(CLI::Range(-1.0, 10.0));
  sub->add_option("--prep-imax", a.prep_imax, "Bound on I during the preparation")
      ->capture_default_str()->check(CLI::Range(1e-12, 1.0));
  CycleOptions& c = a.cycle;
  sub->add_option("--pmax", c.max_pressure, "Highest pressure of the cycle, Pa")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--factor", c.factor, "Ratio of successive pressure levels")
      ->capture_default_str()->check(CLI::Range(1.000001, 1e6));
  sub->add_option("--imax-up", c.inertia_up, "Bound on I on the way up")
      ->capture_default_str()->check(CLI::Range(1e-12, 1.0));
  sub->add_option("--imax-down", c.inertia_down, "Bound on I on the way down")
      ->capture_default_str()->check(CLI::Range(1e-12, 1.0));
  sub->add_option("--imax-down-contraction", c.inertia_down_contraction,
                  "On the way down, the bound on I while the cell contracts (0: --imax-down "
                  "both ways; as for cycle)")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
  sub->add_option("--mu", c.friction, "Friction coefficient of the cycle (0: series A0)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  add_solver_option(sub, a.solver, "Back-end of each level's relaxation (as for cycle)");
  add_quasistatic_options(sub, c.newton, c.automatic, c.minimize, a.quasistatic);
  add_dem_options(sub, c.dem, 1e-3);
  add_checkpoint_option(sub, c.dem);
  sub->remove_option(sub->get_option("--imax"));

  const CLI::Option* phi0 = sub->get_option("--phi0");
  return [args, phi0]() {
    EnsembleArgs& a = *args;
    if (phi0->count() == 0) adopt_sample_phi0(a);
    if (a.aggregate_only) {
      print_aggregate(a.out);
      return kExitOk;
    }
    solver_kind_from_string(a.solver);  // fail early on a bad name
    fs::create_directories(a.out);
    if (a.sample >= 0) return run_sample(a, a.sample);
    const int rc = run_workers(a);
    print_aggregate(a.out);
    return rc;
  };
}

Command add_aggregate(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand(
      "aggregate",
      "Mean and standard deviation over the sample folders present in an ensemble "
      "directory: DIR/mean.csv (per cycle level) and DIR/prepare-mean.csv (prepared "
      "states, as in Table I).");
  sub->add_option("dir", *dir, "Ensemble directory")->required()->check(CLI::ExistingDirectory);
  return [dir]() {
    print_aggregate(*dir);
    return kExitOk;
  };
}

}  // namespace granpack::cli
