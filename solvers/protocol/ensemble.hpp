#pragma once
// Ensembles of samples of one series (paper: 5 samples of 4000 beads, error bars = one
// standard deviation). Layout of an ensemble directory DIR:
//
//   DIR/sample-K/initial.gps    the prepared state of sample K (seed = base seed + K)
//   DIR/sample-K/prepare.json   its report (analysis/state_report.hpp keys) + parameters
//   DIR/sample-K/cycle.csv, states/, summary.json   its pressure cycle (cycle_run.hpp)
//   DIR/mean.csv                per level: mean and standard deviation over the samples
//   DIR/prepare-mean.csv        the same for the prepared states (Table I of the paper)
//
// Samples are independent: they may run in one process after another, in parallel
// processes, or on other machines (a batch array job), into the same DIR on a shared
// file system; aggregate_ensemble() reads whichever sample folders exist.
#include <string>
#include <vector>

namespace granpack {

// "sample-K" folder name.
std::string sample_dir_name(int sample);

struct EnsembleAggregate {
  std::vector<int> samples;        // sample numbers with a cycle table, increasing
  std::vector<int> complete;       // of which the cycle is complete
  int levels = 0;                  // rows of mean.csv
  int prepared = 0;                // samples with a prepare.json
};

// Writes DIR/mean.csv and DIR/prepare-mean.csv (docs/cycle.md) from the sample folders
// present. Per level, over the samples that have finished it: level, branch, pressure (the
// level's P), samples, then for each numeric column X of the cycle table (pressure
// included) X_mean and X_sd (sample standard deviation, n - 1 in the
// denominator; nan with one sample), and `samples`. Throws InputError when DIR holds no
// sample, or when samples disagree on a level's branch or pressure (different series).
EnsembleAggregate aggregate_ensemble(const std::string& dir);

// Columns of DIR/mean.csv.
std::vector<std::string> ensemble_mean_columns();

// Quantities of DIR/prepare-mean.csv (each as _mean and _sd).
const std::vector<std::string>& prepare_stat_keys();

}  // namespace granpack
