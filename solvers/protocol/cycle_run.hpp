#pragma once
// A whole pressure cycle (protocol/pressure_cycle.hpp) run into a directory, resumable:
//
//   DIR/cycle.csv        one row per finished level, columns cycle_columns() (docs/cycle.md)
//   DIR/states/level-NNN.gps   the equilibrium state of level NNN (native, exact)
//   DIR/summary.json     parameters, progress and result (keys: docs/cycle.md); of the
//                        levels it lists only the collapsed ones and, once complete,
//                        delta_phi_irr at the up pressures: per-level data is the table's
//
// Each level's state is written first, then the table is rewritten whole (temporary file
// + rename), then the summary: a level counts as finished when its row is in the table
// and its state file exists. The row carries what a resumed run needs of the level
// (next_switch_tol, auto's carried switch tolerance). Run again with the same parameters, the cycle resumes after
// the last finished level, from that level's state file. Every level, in a fresh run as
// in a resumed one, starts from the state file of the level before (read back exactly),
// so a resumed run ends with the same table as an uninterrupted one (wall_seconds
// apart). A directory started with other parameters is refused (InputError naming the
// parameters that differ); the step budget and the progress output may change.
//
// A level that does not reach equilibrium (step budget, numerical failure) or is
// interrupted ends the run without a row; its last state goes to
// DIR/states/level-NNN-unfinished.gps for inspection (not after a numerical failure: that
// state is not one to write). An exception on the way (an unwritable directory, a state
// that fails validation) leaves summary.json with status "failed" and its message.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/state_io.hpp"  // write_text_atomic
#include "protocol/pressure_cycle.hpp"

namespace granpack {

// The table's header, in order.
const std::vector<std::string>& cycle_columns();
// The cost columns: SolveCost's counts (dem_steps ... newton_attempts), after steps and
// wall_seconds; tables written before they existed lack them, and read back with those
// fields empty.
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
  // The grains' elastic limit tau, Pa (Material::max_shear_stress; 0: the material's
  // default): the first finished level whose largest tau_max (eqs. 8-9) passes it is
  // reported once through on_warning. Reporting only: not a parameter of the run.
  double elastic_limit = 0.0;
  std::function<void(const std::string& warning)> on_warning;
  // Also DIR/vtu/level-NNN.vtu and level-NNN-contacts.vtu per finished level and
  // DIR/vtu/cycle.pvd (io/vtu_writer.hpp), for ParaView. Output only: not recorded.
  bool vtu = false;
  // Called before each level is relaxed (progress output); may be empty.
  std::function<void(const CycleLevel&, int n_levels)> on_level_start;
  // Called after each finished level with its row and what its relaxation did
  // (RelaxSummary::message); may be empty.
  std::function<void(const CycleRow&, const std::string& message, int n_levels)> on_level_done;

  // The run's own field (model/option_fields.hpp); `cycle` has its list.
  template <class Self, class Visit>
  static void for_each_field(Self& o, Visit&& visit) {
    visit(FieldInfo("collapse_ratio", "A level whose mean static stress fell below this fraction "
                                      "of P during its DEM relaxation collapsed: said on stderr, "
                                      "listed in summary.json \"collapses\"; reporting only")
              .in(closed_open_range(0.0, 1.0)).grouped(kDiagnostics).not_recorded(),
          o.collapse_stress_ratio);
    visit(FieldInfo("elastic_limit", "The grains' elastic limit, the largest shear stress "
                                     "tau_max (paper eq. 9) they carry, Pa (0: the material's, "
                                     "glass 1e9): the first level past it is warned about on "
                                     "stderr; reporting only")
              .in(at_least(0.0)).grouped(kDiagnostics).not_recorded(),
          o.elastic_limit);
    visit(FieldInfo("vtu", "Also write DIR/vtu/level-NNN.vtu and level-NNN-contacts.vtu per "
                           "level and DIR/vtu/cycle.pvd for ParaView (docs/state-format.md)")
              .not_recorded(),
          o.vtu);
  }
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
// "parameters"): the recorded fields of the cycle's option lists (everything that changes
// the states; budgets and reporting knobs may change), keyed by their keywords, plus
// input_digest (hex FNV-1a of the input file's bytes) and p0 (the resolved P0). DEM reads
// none of the quasistatic back-ends' options: a DEM cycle records their defaults, so that
// its directory resumes whatever they are; likewise fixed_switch_tol (auto only).
nlohmann::json cycle_parameters(const CycleOptions& options, double p0,
                                const std::string& input_digest);

// summary.json's "schema": 3 keeps no per-level arrays (the carried switch tolerances
// are the table's next_switch_tol column); 2 keys the parameters by the
// fields' keywords and keeps "switch_tol", "pressures" and "branches" arrays. A summary
// without the number is schema 1 (granpack before the field lists: some keys named after
// the struct members, each parameter recorded from the day it became one). Schema 3
// records the criteria's reading (--criteria) and keeps no per-level arrays (the carried
// switch tolerances are cycle.csv's next_switch_tol column).
constexpr int kCycleSchema = 3;

// The "parameters" of schema `schema` as schema `schema` + 1 records them: renamed keys,
// and the parameters added since at the values they had then (2 -> 3: the same). Throws
// InputError for an unknown schema.
nlohmann::json upgrade_cycle_parameters(const nlohmann::json& parameters, int schema);

// The parameters of a summary.json, upgraded to kCycleSchema.
nlohmann::json current_cycle_parameters(const nlohmann::json& summary);

// DIR/summary.json of a directory a run resumes: InputError naming the parameters that
// differ from `params` (cycle_parameters of the options `options`), or the switch
// tolerances a summary of schema 1 or 2 carries from its finished levels ("switch_tol";
// empty if none, and for schema 3, whose table carries them).
std::vector<double> resume_summary(const std::string& summary_path, const nlohmann::json& params,
                                   const CycleOptions& options);

// Rows of DIR/cycle.csv as text fields, header checked (InputError otherwise); a table
// without the cost columns (older runs) gives them as empty fields.
std::vector<std::vector<std::string>> read_cycle_table(const std::string& csv_path);

// 64-bit FNV-1a of a file's bytes as 16 hex digits (throws InputError if unreadable).
std::string file_digest(const std::string& path);

}  // namespace granpack
