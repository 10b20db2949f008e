#include "protocol/cycle_run.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "analysis/cycle_irreversibility.hpp"
#include "io/json_file.hpp"
#include "io/state_io.hpp"
#include "model/errors.hpp"

namespace granpack {

namespace fs = std::filesystem;

namespace {

// The columns of the tables written before 2026-12-20 (no cost columns).
const std::vector<std::string>& legacy_columns() {
  static const std::vector<std::string> columns = {
      "level", "branch", "pressure", "kappa", "phi", "z", "z_star", "x0",
      "Z2", "M1", "M2", "w_tilde", "Z53_tilde", "max_force_residual", "steps",
      "wall_seconds"};
  return columns;
}

}  // namespace

const std::vector<std::string>& cycle_cost_columns() {
  static const std::vector<std::string> columns = {
      "dem_steps", "iterations", "factorizations", "krylov_iterations", "newton_attempts"};
  return columns;
}

const std::vector<std::string>& cycle_columns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c = legacy_columns();
    c.insert(c.end(), cycle_cost_columns().begin(), cycle_cost_columns().end());
    c.push_back("min_stress_ratio");  // added 2026-12-21
    return c;
  }();
  return columns;
}

namespace {
// The widths of the tables granpack has written, oldest first: the legacy columns, then
// the cost columns, then min_stress_ratio. An older table has a prefix of today's columns.
const std::vector<std::size_t>& table_widths() {
  static const std::vector<std::size_t> widths = {
      legacy_columns().size(), legacy_columns().size() + cycle_cost_columns().size(),
      cycle_columns().size()};
  return widths;
}

std::string fmt(double v) { return format_number(v, 12); }

// The header of the first `width` columns (all by default).
std::string header_line(std::size_t width = cycle_columns().size()) {
  std::string h;
  for (std::size_t c = 0; c < width; ++c) h += (h.empty() ? "" : ",") + cycle_columns()[c];
  return h;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::string state_name(int level, const char* suffix = "") {
  char buf[64];
  std::snprintf(buf, sizeof buf, "level-%03d%s.gps", level, suffix);
  return buf;
}

// Row text fields -> JSON object keyed by column (numbers where they parse).
nlohmann::json fields_json(const std::vector<std::string>& f) {
  nlohmann::json j;
  const auto& cols = cycle_columns();
  for (std::size_t c = 0; c < cols.size() && c < f.size(); ++c) {
    if (cols[c] == "branch") {
      j[cols[c]] = f[c];
      continue;
    }
    if (f[c].empty()) {  // a cost column of an older table: not recorded
      j[cols[c]] = nullptr;
      continue;
    }
    const double v = std::strtod(f[c].c_str(), nullptr);
    const auto& costs = cycle_cost_columns();
    const bool count = cols[c] == "level" || cols[c] == "steps" ||
                       std::count(costs.begin(), costs.end(), cols[c]) > 0;
    if (count)
      j[cols[c]] = static_cast<long>(v);
    else
      j[cols[c]] = v;
  }
  return j;
}

}  // namespace

std::string format_cycle_row(const CycleRow& r) {
  char wall[32];
  std::snprintf(wall, sizeof wall, "%.3f", r.wall_seconds);
  std::string s = std::to_string(r.level.index) + "," + to_string(r.level.branch);
  for (double v : {r.level.pressure, r.kappa, r.phi, r.z, r.z_star, r.x0, r.Z2, r.M1, r.M2,
                   r.w_tilde, r.Z53_tilde, r.max_force_residual})
    s += "," + fmt(v);
  s += "," + std::to_string(r.steps) + "," + wall;
  for (long v :
       {r.dem_steps, r.iterations, r.factorizations, r.krylov_iterations, r.newton_attempts})
    s += "," + (v >= 0 ? std::to_string(v) : std::string());
  s += "," + (std::isnan(r.min_stress_ratio) ? std::string() : fmt(r.min_stress_ratio));
  return s;
}

std::string file_digest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open " + path);
  std::uint64_t h = 1469598103934665603ULL;
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    for (std::streamsize k = 0; k < in.gcount(); ++k) {
      h ^= static_cast<unsigned char>(buf[k]);
      h *= 1099511628211ULL;
    }
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

namespace {

// The quasistatic back-ends' options that the command line sets (docs/cli.md) and that
// change the result, as the cycle's parameters record them (budgets such as
// MinimizeOptions::max_seconds may change on a resume, as the step budget may).
nlohmann::json quasistatic_parameters(const NewtonOptions& n, const AutoOptions& a,
                                      const MinimizeOptions& m) {
  return {{"newton_tol", n.tol_force},
          {"linear_solver", to_string(n.linear_solver)},
          {"preconditioner", to_string(n.preconditioner)},
          {"preconditioner_refresh", n.refresh_krylov_iterations},
          {"single_precision_preconditioner", n.single_precision_preconditioner},
          {"inexact", n.inexact},
          {"reuse_factors", n.reuse_factors},
          {"newton_unsettled", n.allow_unsettled_start},
          {"newton_divergence", n.divergence_ratio},
          {"newton_backbone_threshold", n.backbone_threshold},
          {"newton_rotation_bound", n.rotation_step_bound},
          {"increments_per_decade", n.increments_per_decade},
          {"switch_tol_force", a.switch_tol_force},
          {"switch_tol_energy", a.switch_tol_energy},
          {"auto_attempt_iterations", a.attempt_iterations},
          {"auto_minimizer_tol", a.minimizer_tol},
          {"auto_minimizer_first", a.minimizer_first},
          {"minimizer_tol", m.tol_force}};
}

}  // namespace

nlohmann::json cycle_parameters(const CycleOptions& o, double p0, const std::string& digest) {
  const DemOptions& d = o.dem;
  // DEM reads none of the quasistatic options: its directories resume whatever they are.
  const bool quasistatic = o.solver != SolverKind::Dem;
  nlohmann::json p = quasistatic ? quasistatic_parameters(o.newton, o.automatic, o.minimize)
                                 : quasistatic_parameters({}, {}, {});
  p.update({{"input_digest", digest},
             {"p0", p0},
             {"pmax", o.max_pressure},
             {"factor", o.factor},
             {"imax_up", o.inertia_up},
             {"imax_down", o.inertia_down},
             {"imax_down_contraction", o.inertia_down_contraction},
             {"mu", o.friction},
             {"solver", to_string(o.solver)},
             {"tol_force", d.criteria.tol_force},
             {"tol_energy", d.criteria.tol_energy},
             {"dt_fraction", d.time_step_fraction},
             {"skin", d.skin},
             {"cell_mass", d.cell_mass_factor},
             {"cell_damping", d.cell_damping},
             {"check_interval", d.check_interval},
             {"quench_free_grains", d.quench_free_grains},
             // Only auto reads it: DEM directories resume whatever the flag.
             {"carry_switch_tol", o.solver != SolverKind::Auto || o.carry_switch_tolerance}});
  // Recorded only when not the default, so that records made before the option resume.
  if (d.criteria.mode != CriteriaMode::Strict) p["criteria"] = to_string(d.criteria.mode);
  return p;
}

std::vector<std::vector<std::string>> read_cycle_table(const std::string& csv_path) {
  std::ifstream in(csv_path);
  if (!in) throw InputError("cannot open " + csv_path);
  std::string line;
  std::vector<std::vector<std::string>> rows;
  if (!std::getline(in, line)) return rows;  // empty file: no rows
  // A table of an older run lacks the later columns: its rows get them empty.
  std::size_t fields = 0;
  for (std::size_t w : table_widths())
    if (line == header_line(w)) fields = w;
  if (fields == 0)
    throw FileError(csv_path, 1, "header is not the cycle table's (" + header_line() + ")");
  long lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    auto f = split_csv(line);
    if (f.size() != fields)
      throw FileError(csv_path, lineno,
                      std::to_string(f.size()) + " fields, expected " + std::to_string(fields));
    f.resize(cycle_columns().size());
    rows.push_back(std::move(f));
  }
  return rows;
}

CycleRunResult run_cycle(const CycleRunOptions& ro) {
  const CycleOptions& o = ro.cycle;
  o.validate();
  if (!(ro.collapse_stress_ratio >= 0.0 && ro.collapse_stress_ratio < 1.0))
    throw InputError("collapse stress ratio " + fmt(ro.collapse_stress_ratio) +
                     ": must be in [0, 1) (a fraction of the level's pressure)");
  if (ro.out_dir.empty()) throw InputError("out: the cycle needs an output directory");
  Packing input = read_state(ro.input);
  const double p0 = o.initial_pressure > 0.0 ? o.initial_pressure : input.pressure;
  if (!(p0 > 0.0))
    throw InputError(ro.input + " records no pressure: give P0 (--pmin)");
  const std::vector<CycleLevel> levels = cycle_levels(p0, o.max_pressure, o.factor);
  const int n_levels = static_cast<int>(levels.size());
  const nlohmann::json params = cycle_parameters(o, p0, file_digest(ro.input));

  const fs::path dir(ro.out_dir), states = dir / "states";
  const fs::path csv = dir / "cycle.csv", summary_path = dir / "summary.json";
  std::error_code ec;
  fs::create_directories(states, ec);
  if (ec) throw InputError("cannot create " + states.string() + ": " + ec.message());

  // A directory started before: the same parameters, or refuse.
  if (fs::exists(csv) && !fs::exists(summary_path))
    throw InputError(dir.string() + " has a cycle.csv but no summary.json: its parameters "
                     "cannot be checked; use another --out");
  if (fs::exists(summary_path)) {
    const nlohmann::json old = read_json_file(summary_path.string());
    const nlohmann::json& was = old.contains("parameters") ? old["parameters"] : nlohmann::json();
    std::string diff;
    // Parameters added since a directory was started take their default there.
    nlohmann::json added = quasistatic_parameters({}, {}, {});
    added["carry_switch_tol"] = true;
    added["imax_down_contraction"] = 0.0;  // before 2026-12-21: inertia_down both ways
    // (such a directory resumes with --imax-down-contraction 0, and the message says so)
    // Before it was a parameter, Newton bounded rotations as translations (1x): a
    // frictional auto or newton directory from then resumes only with
    // --newton-rotation-bound 1 (DEM directories record the defaults, as above; for
    // mu = 0 there are no rotation unknowns).
    if (o.solver != SolverKind::Dem && o.friction > 0.0) added["newton_rotation_bound"] = 1.0;
    for (auto it = params.begin(); it != params.end(); ++it) {
      const bool same = was.contains(it.key()) ? was[it.key()] == it.value()
                                               : added.contains(it.key()) && added[it.key()] == it.value();
      if (!same)
        diff += (diff.empty() ? "" : "; ") + it.key() + " = " +
                (was.contains(it.key())     ? was[it.key()].dump()
                 : added.contains(it.key()) ? "not recorded (" + added[it.key()].dump() + " then)"
                                            : std::string("(none)")) +
                " in " + dir.string() + ", " + it.value().dump() + " now";
    }
    if (!diff.empty())
      throw InputError(dir.string() + " holds a cycle run with other parameters (" + diff +
                       "): run with the same input and options to resume, or use another "
                       "--out");
  }

  // Finished levels: consecutive rows from level 0 whose state file exists.
  std::vector<std::string> lines;
  std::vector<nlohmann::json> row_objects;
  // auto: per finished level, the switch tolerance the next level on its branch starts
  // with (next_switch_tolerance), kept in summary.json so that a resumed run makes the
  // same choices. Written before the level's table row, so never behind the table.
  std::vector<double> carried;
  if (fs::exists(summary_path)) {
    const nlohmann::json old = read_json_file(summary_path.string());
    if (old.contains("switch_tol") && old["switch_tol"].is_array())
      for (const auto& v : old["switch_tol"])
        if (v.is_number()) carried.push_back(v.get<double>());
  }
  if (fs::exists(csv)) {
    const auto rows = read_cycle_table(csv.string());
    for (const auto& f : rows) {
      const int k = static_cast<int>(lines.size());
      if (k >= n_levels || std::atoi(f[0].c_str()) != k || f[1] != to_string(levels[k].branch) ||
          std::fabs(std::strtod(f[2].c_str(), nullptr) - levels[k].pressure) >
              1e-9 * levels[k].pressure ||
          !fs::exists(states / state_name(k)))
        break;
      std::string line;
      for (const auto& s : f) line += (line.empty() ? "" : ",") + s;
      lines.push_back(line);
      row_objects.push_back(fields_json(f));
    }
  }

  CycleRunResult result;
  result.levels_total = n_levels;
  result.levels_resumed = static_cast<int>(lines.size());
  result.levels_done = result.levels_resumed;

  // Finished levels whose network collapsed (CycleRunOptions::collapse_stress_ratio).
  auto collapsed_levels = [&] {
    std::vector<int> levels_collapsed;
    for (const auto& r : row_objects)
      if (r["min_stress_ratio"].is_number() &&
          r["min_stress_ratio"].get<double>() < ro.collapse_stress_ratio)
        levels_collapsed.push_back(r["level"].get<int>());
    return levels_collapsed;
  };
  auto write_table = [&] {
    std::string text = header_line() + "\n";
    for (const auto& l : lines) text += l + "\n";
    write_text_atomic(csv.string(), text);
  };
  const double modulus = input.material.effective_modulus();  // E~ of eq. (14), Pa
  auto write_summary = [&](const std::string& status, const std::string& message) {
    nlohmann::json s;
    s["format"] = "granpack-cycle 1";
    s["input"] = ro.input;
    s["parameters"] = params;
    s["levels_total"] = n_levels;
    s["levels_done"] = static_cast<int>(lines.size());
    s["complete"] = static_cast<int>(lines.size()) == n_levels;
    s["status"] = status;
    s["message"] = message;
    s["switch_tol"] = carried;
    nlohmann::json pressures = nlohmann::json::array(), branches = nlohmann::json::array();
    for (const auto& l : levels) {
      pressures.push_back(l.pressure);
      branches.push_back(to_string(l.branch));
    }
    s["pressures"] = pressures;
    s["branches"] = branches;
    long steps = 0;
    double wall = 0.0;
    for (const auto& r : row_objects) {
      steps += r["steps"].get<long>();
      wall += r["wall_seconds"].get<double>();
    }
    s["total_steps"] = steps;
    s["total_wall_seconds"] = wall;
    s["collapse_stress_ratio"] = ro.collapse_stress_ratio;
    s["collapses"] = collapsed_levels();
    s["initial"] = row_objects.empty() ? nlohmann::json() : row_objects.front();
    const int top = n_levels / 2;  // index of the Pmax level
    s["top"] = static_cast<int>(row_objects.size()) > top ? row_objects[top] : nlohmann::json();
    const bool complete = static_cast<int>(row_objects.size()) == n_levels;
    s["final"] = complete ? row_objects.back() : nlohmann::json();
    s["delta_phi_cycle"] =
        complete ? nlohmann::json(row_objects.back()["phi"].get<double>() -
                                  row_objects.front()["phi"].get<double>())
                 : nlohmann::json();
    // Delta Phi_irr(P) and Delta w~_ext (eq. 14) of a complete cycle: the up branch, and the
    // down branch with the Pmax level it starts from.
    s["delta_phi_irr"] = nlohmann::json();
    s["delta_w_ext"] = nlohmann::json();
    if (complete && n_levels >= 3) {
      std::vector<BranchPoint> up, down;
      for (const auto& r : row_objects) {
        const BranchPoint b{r["pressure"].get<double>(), r["phi"].get<double>()};
        (r["branch"].get<std::string>() == "up" ? up : down).push_back(b);
      }
      down.push_back(up.back());
      try {  // a table edited by hand could have unmatched levels: report, do not fail the run
        const CycleIrreversibility irr = cycle_irreversibility(up, down, modulus);
        nlohmann::json pts = nlohmann::json::array();
        for (const auto& q : irr.points)
          pts.push_back({{"pressure", q.pressure}, {"delta_phi", q.delta_phi}});
        s["delta_phi_irr"] = pts;
        s["delta_w_ext"] = irr.delta_w_ext;  // E~ a^3 per grain
      } catch (const InputError& e) {
        s["delta_phi_irr_error"] = e.what();
      }
    }
    write_text_atomic(summary_path.string(), s.dump(2) + "\n");
  };

  write_table();  // drops rows of levels no longer finished (state file deleted)
  write_summary(lines.size() == levels.size() ? "complete" : "running", "");

  Packing packing =
      lines.empty() ? std::move(input) : read_state((states / state_name(lines.size() - 1)).string());
  for (int k = static_cast<int>(lines.size()); k < n_levels; ++k) {
    const CycleLevel& level = levels[k];
    if (o.dem.interrupted && o.dem.interrupted()) {
      result.termination = Termination::Interrupted;
      result.message = "interrupted before level " + std::to_string(k);
      write_summary(to_string(result.termination), result.message);
      result.collapses = collapsed_levels();
      return result;
    }
    if (ro.on_level_start) ro.on_level_start(level, n_levels);
    const bool carry = o.solver == SolverKind::Auto && o.carry_switch_tolerance && k > 0 &&
                       levels[k - 1].branch == level.branch &&
                       static_cast<int>(carried.size()) >= k;
    LevelOutcome out = run_level(packing, level, o, carry ? carried[k - 1] : 0.0);
    if (!out.summary.equilibrium()) {
      write_state(packing, (states / state_name(k, "-unfinished")).string());
      result.termination = out.summary.termination;
      result.message = "level " + std::to_string(k) + " (P = " + fmt(level.pressure) +
                       " Pa): " + out.summary.message;
      write_summary(to_string(out.summary.termination), result.message);
      result.collapses = collapsed_levels();
      return result;
    }
    const fs::path state = states / state_name(k);
    write_state(packing, state.string());
    fs::remove(states / state_name(k, "-unfinished"), ec);
    carried.resize(k, 0.0);  // 0: the default (an older directory kept none)
    carried.push_back(next_switch_tolerance(out.summary, o.automatic.switch_tol_force,
                                            o.dem.criteria.tol_force, o.automatic.retry_factor));
    write_summary("running", "");
    lines.push_back(format_cycle_row(out.row));
    row_objects.push_back(fields_json(split_csv(lines.back())));
    write_table();
    write_summary(k + 1 == n_levels ? "complete" : "running", "");
    result.rows_run.push_back(out.row);
    result.levels_done = k + 1;
    if (ro.on_level_done) ro.on_level_done(out.row, out.summary.message, n_levels);
    // The next level starts from the file, as a resumed run would.
    packing = read_state(state.string());
  }
  result.termination = Termination::Converged;
  result.message = result.levels_resumed == n_levels ? "cycle already complete" : "cycle complete";
  result.collapses = collapsed_levels();
  return result;
}

}  // namespace granpack
