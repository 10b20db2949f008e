#pragma once
// A whole pressure cycle (protocol/pressure_cycle.hpp) run into a directory, resumable:
//
//   DIR/cycle.csv        one row per finished level, columns kCycleColumns (docs/cycle.md)
//   DIR/states/level-NNN.gps   the equilibrium state of level NNN (native, exact)
//   DIR/summary.json     parameters, progress and result (keys: docs/cycle.md)
//
// Each level's state is written first, then the table is rewritten whole (temporary file
// + rename), then the summary: a level counts as finished when its row is in the table
// and its state file exists. Run again with the same parameters, the cycle resumes after
// the last finished level, from that level's state file. Every level, in a fresh run as
// in a resumed one, starts from the state file of the level before (read back exactly),
// so a resumed run ends with the same table as an uninterrupted one (wall_seconds
// apart). A directory started with other parameters is refused (InputError naming the
// parameters that differ); the step budget and the progress output may change.
//
// A level that does not reach equilibrium (step budget, numerical failure) or is
// interrupted ends the run without a row; its last state goes to
// DIR/states/level-NNN-unfinished.gps for inspection.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/state_io.hpp"  // write_text_atomic
#include "protocol/pressure_cycle.hpp"

namespace granpack {

// The table's header, in order.
const std::vector<std::string>& cycle_columns();
// The cost columns (dem_steps ... newton_attempts) are the last ones; tables written
// before they existed have the columns before them only, and read back with those fields
// empty.
const std::vector<std::string>& cycle_cost_columns();

// "level,branch,...\n" row text of the table (no newline).
std::string format_cycle_row(const CycleRow& row);

// A level whose min_stress_ratio (the least mean static stress of its DEM stages over
// P) falls below this collapsed: its network lost rigidity on the way and jammed again
// (D, n = 1000, unloading at I <= 1e-5 both ways: 1e-4). A sqrt(10) loading step starts
// at 0.32 and an unloading one falls to 0.65-1.0 P (D n = 1000, I_down 1e-5), so a rigid
// network stays far above.
constexpr double kCollapseStressRatio = 1e-2;

struct CycleRunOptions {
  std::string input;    // state file of the initial packing
  std::string out_dir;  // DIR
  CycleOptions cycle;
  // The collapse threshold (kCollapseStressRatio) of summary.json's "collapses" and of
  // the progress lines. Reporting only: not a parameter of the run.
  double collapse_stress_ratio = kCollapseStressRatio;
  // Also DIR/vtu/level-NNN.vtu and level-NNN-contacts.vtu per finished level and
  // DIR/vtu/cycle.pvd (io/vtu_writer.hpp), for ParaView. Output only: not a parameter.
  bool vtu = false;
  // Called before each level is relaxed (progress output); may be empty.
  std::function<void(const CycleLevel&, int n_levels)> on_level_start;
  // Called after each finished level with its row and what its relaxation did
  // (RelaxSummary::message); may be empty.
  std::function<void(const CycleRow&, const std::string& message, int n_levels)> on_level_done;
};

struct CycleRunResult {
  Termination termination = Termination::Converged;  // Converged: every level finished
  std::string message;
  int levels_total = 0;
  int levels_done = 0;     // finished levels, resumed ones included
  int levels_resumed = 0;  // found finished in DIR at start
  std::vector<CycleRow> rows_run;  // rows computed by this call
  std::vector<int> collapses;      // finished levels that collapsed (collapse_stress_ratio)
};

// Runs (or resumes) the cycle. Throws InputError on bad options, an unreadable input, a
// DIR holding another cycle or a malformed table.
CycleRunResult run_cycle(const CycleRunOptions& options);

// The parameters a resumed run must share with the one that started DIR (summary.json
// "parameters"): everything that changes the states. input_digest: hex FNV-1a of the input
// file's bytes; p0: the resolved P0.
nlohmann::json cycle_parameters(const CycleOptions& options, double p0,
                                const std::string& input_digest);

// Rows of DIR/cycle.csv as text fields, header checked (InputError otherwise); a table
// without the cost columns (older runs) gives them as empty fields.
std::vector<std::vector<std::string>> read_cycle_table(const std::string& csv_path);

// 64-bit FNV-1a of a file's bytes as 16 hex digits (throws InputError if unreadable).
std::string file_digest(const std::string& path);

}  // namespace granpack
