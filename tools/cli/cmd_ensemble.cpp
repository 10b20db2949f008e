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
#include "io/directory_lock.hpp"
#include "field_options.hpp"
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
  std::string out;
  int samples = 5, sample = -1, jobs = 0;
  bool aggregate_only = false, quiet = false;
  PreparationOptions prep;  // the base seed; the DEM is the cycle's
  CycleOptions cycle;
};

// Prepare (unless done) and cycle sample K in this process.
int run_sample(const EnsembleArgs& a, int k) {
  const fs::path dir = fs::path(a.out) / sample_dir_name(k);
  fs::create_directories(dir);
  const DirectoryLock lock(DirectoryLock::file_in(dir.string()), "ensemble " + sample_dir_name(k));
  PreparationOptions prep = a.prep;
  prep.gas.seed += static_cast<std::uint64_t>(k);
  prep.dem = a.cycle.dem;
  const nlohmann::json params = preparation_parameters(prep);
  const PreparationFiles files{dir / "initial.gps", dir / "initial-unfinished.gps",
                               dir / "prepare.json"};
  const std::string label = sample_dir_name(k) + " prepare " + to_string(prep.protocol);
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
  share_newton_target(run.cycle.newton, run.cycle.minimize);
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

// The command line of one worker: this ensemble with --sample k (the cycle's and the
// back-ends' options from their field lists).
std::vector<std::string> worker_args(const EnsembleArgs& a, int k) {
  const CycleOptions& c = a.cycle;
  std::vector<std::string> v = {
      "granpack", "ensemble", "--out", a.out, "--sample", std::to_string(k),
      "--checkpoint-seconds", shortest_number(c.dem.checkpoint_seconds),
      "--threads", std::to_string(worker_threads(a))};
  auto add = [&v](std::vector<std::string> words) {
    for (std::string& w : words) v.push_back(std::move(w));
  };
  add(field_words(a.prep));
  add(field_words(c, {"pmin"}));
  add(field_words(c.dem.criteria));
  add(field_words(c.dem, {"imax", "imax_contraction", "threads"}));
  add(quasistatic_words(c.newton, c.automatic, c.minimize));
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

constexpr const char* kEnsembleHelp =
    "K samples of one series: for each sample K (seed = --seed + K), prepare a state "
    "(DIR/sample-K/initial.gps) and run its pressure cycle (DIR/sample-K/cycle.csv, as "
    "granpack cycle). Without --sample, runs the samples in parallel worker processes "
    "(--jobs) and then aggregates (DIR/mean.csv: mean and standard deviation per level, "
    "DIR/prepare-mean.csv: the prepared states, as in Table I). With --sample K, runs "
    "that sample only, in this process (for batch schedulers); `granpack aggregate DIR` "
    "then collects. Interrupted and run again, every sample resumes.";

// How each sample is prepared (as prepare; the seed is the base seed).
void add_sample_preparation_options(CLI::App* sub, EnsembleArgs& a) {
  add_fields(sub, a.prep);
  sub->get_option("--seed")->description("Base seed; sample K uses seed + K");
  sub->get_option("--pressure")->description(
      "Preparation pressure = P0 of the cycle, Pa (paper: 1e4 for A and C, 1e3 for B and D)");
  sub->get_option("--protocol")->description("Preparation procedure A, B, C or D (A0: A, --mu 0)");
}

void add_ensemble_options(CLI::App* sub, EnsembleArgs& a) {
  sub->add_option("--out,-o", a.out, "Ensemble directory DIR")->required();
  sub->add_option("--samples", a.samples, "Number of samples K = 0 .. samples-1")
      ->capture_default_str()->check(CLI::Range(1, 100000));
  sub->add_option("--sample", a.sample, "Run only sample K, in this process")
      ->check(CLI::Range(0, 100000000));
  sub->add_option("--jobs,-j", a.jobs, "Worker processes at a time (default: the cores)")
      ->check(CLI::Range(1, 4096));
  sub->add_flag("--aggregate", a.aggregate_only, "Only aggregate the samples present in DIR");
  sub->add_flag("--quiet,-q", a.quiet, "No progress lines");
  add_sample_preparation_options(sub, a);
  CycleOptions& c = a.cycle;
  add_fields(sub, c, {"pmin"});  // P0 is the preparation pressure
  add_quasistatic_options(sub, c.newton, c.automatic, c.minimize);
  add_dem_options(sub, c.dem, 1e-3, {"imax", "imax_contraction"});
  add_checkpoint_option(sub, c.dem);
}

}  // namespace

Command add_ensemble(CLI::App& app) {
  auto args = std::make_shared<EnsembleArgs>();
  CLI::App* sub = app.add_subcommand("ensemble", kEnsembleHelp);
  add_ensemble_options(sub, *args);
  const CLI::Option* phi0 = sub->get_option("--phi0");
  return [args, phi0]() {
    EnsembleArgs& a = *args;
    if (phi0->count() == 0) adopt_sample_phi0(a);
    if (a.aggregate_only) {
      print_aggregate(a.out);
      return kExitOk;
    }
    fs::create_directories(a.out);
    if (a.sample >= 0) return run_sample(a, a.sample);
    const DirectoryLock lock(DirectoryLock::file_in(a.out), "ensemble");  // the workers lock their samples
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
