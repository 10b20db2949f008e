#pragma once
// Python keywords onto Options structs, by option name: the keyword `imax_up` is the CLI's
// `--imax-up` with `_` for `-`, with the CLI's range and message. One table per Python
// function (kwargs.cpp); apply_keywords is the one generic mapping.
#include <pybind11/pybind11.h>

#include <CLI/CLI.hpp>
#include <string>

#include "analysis/state_report.hpp"
#include "predict/homogeneous_strain.hpp"
#include "protocol/cycle_run.hpp"
#include "protocol/preparation.hpp"
#include "relax/relaxer.hpp"
#include "shared_options.hpp"

namespace granpack::python {

// The keywords of granpack.relax: RelaxOptions plus what `granpack relax` applies first.
struct RelaxKeywords {
  double pressure = 0.0;
  double mu = -1.0;  // < 0: the state's
  double dilate = 0.0, agitate = 0.0;
  std::uint64_t seed = 1;
  std::string solver = "dem";
  cli::QuasistaticArgs quasistatic;
  RelaxOptions relax;
};

struct PrepareKeywords {
  std::string protocol = "A";
  PreparationOptions prep;
};

struct CycleKeywords {
  std::string solver = "dem";
  cli::QuasistaticArgs quasistatic;
  CycleRunOptions run;
};

struct AnalyzeKeywords {
  double pressure = 0.0;
  bool rigidity = false;
  AnalysisOptions analysis;
};

struct PredictKeywords {
  std::vector<double> phi, pressure;
  HomogeneousStrainOptions options;
};

// The option tables: the same CLI11 options as the sub-command of that name (docs/cli.md),
// without the files and the output switches. When the Options structs carry their own
// field lists (one list per struct: name, flag, member, range, default), these functions
// iterate those lists instead; nothing else in tools/python changes.
void relax_table(CLI::App& table, RelaxKeywords& k);
void prepare_table(CLI::App& table, PrepareKeywords& k);
void cycle_table(CLI::App& table, CycleKeywords& k);
void analyze_table(CLI::App& table, AnalyzeKeywords& k);
void predict_table(CLI::App& table, PredictKeywords& k);

// Parses `kwargs` with `table` as if `--name value` had been given on the command line:
// True for a flag gives the flag, False leaves it out; a list gives one value per item.
// Throws pybind11::type_error naming an unknown keyword and pybind11::value_error with the
// option's message on a bad value (out of range, wrong type, a required option missing).
void apply_keywords(CLI::App& table, const pybind11::dict& kwargs, const std::string& function);

}  // namespace granpack::python
