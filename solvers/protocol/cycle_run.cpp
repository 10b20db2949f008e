#include "protocol/cycle_run.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "analysis/contact_stress.hpp"
#include "analysis/cycle_irreversibility.hpp"
#include "contact/static_forces.hpp"
#include "io/field_record.hpp"
#include "io/json_file.hpp"
#include "io/state_io.hpp"
#include "io/vtu_writer.hpp"
#include "model/errors.hpp"
#include "model/option_fields.hpp"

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
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c;
    const SolveCost none;
    SolveCost::for_each_count(none, [&c](const char* name, long) { c.push_back(name); });
    return c;
  }();
  return columns;
}

const std::vector<std::string>& cycle_columns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c = legacy_columns();
    c.insert(c.end(), cycle_cost_columns().begin(), cycle_cost_columns().end());
    c.push_back("min_stress_ratio");  // added 2026-12-21
    c.push_back("next_switch_tol");   // summary.json schema 3 (before: its "switch_tol" array)
    return c;
  }();
  return columns;
}

namespace {
// The widths of the tables granpack has written, oldest first: the legacy columns, then
// the cost columns, then min_stress_ratio, then next_switch_tol. An older table has a
// prefix of today's columns.
const std::vector<std::size_t>& table_widths() {
  static const std::vector<std::size_t> widths = {
      legacy_columns().size(), legacy_columns().size() + cycle_cost_columns().size(),
      cycle_columns().size() - 1, cycle_columns().size()};
  return widths;
}

std::string fmt(double v) { return format_number(v, 12); }
// The shortest text that reads back as the same double (a value a resumed run reuses).
std::string exact(double v) { return nlohmann::json(v).dump(); }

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

// --vtu: DIR/vtu/level-NNN.vtu and level-NNN-contacts.vtu for `level`, and DIR/vtu/cycle.pvd
// listing every level found there, the level index as its time (ParaView's time slider).
void write_level_vtu(const Packing& packing, const fs::path& dir, int level, int n_levels) {
  fs::create_directories(dir);
  const std::string name = state_name(level).substr(0, 9) + ".vtu";
  write_vtu(packing, (dir / name).string());
  std::vector<PvdEntry> entries;
  for (int k = 0; k < n_levels; ++k) {
    const std::string grains = state_name(k).substr(0, 9) + ".vtu";
    if (!fs::exists(dir / grains)) continue;
    entries.push_back({double(k), 0, grains});
    entries.push_back({double(k), 1, fs::path(contacts_vtu_path(grains)).string()});
  }
  write_pvd(entries, (dir / "cycle.pvd").string());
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
  SolveCost::for_each_count(r, [&s](const char*, long v) {
    s += "," + (v >= 0 ? std::to_string(v) : std::string());  // < 0: not known
  });
  s += "," + (std::isnan(r.min_stress_ratio) ? std::string() : fmt(r.min_stress_ratio));
  s += "," + exact(r.next_switch_tol);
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

nlohmann::json cycle_parameters(const CycleOptions& o, double p0, const std::string& digest) {
  const bool quasistatic = o.solver != SolverKind::Dem;
  const CycleOptions defaults;
  nlohmann::json p = {{"input_digest", digest}, {"p0", p0}};
  record_fields(o, p);
  if (o.solver != SolverKind::Auto) p["fixed_switch_tol"] = false;  // only auto reads it
  record_fields(o.dem.criteria, p);
  record_fields(o.dem, p, {"imax", "imax_contraction"});  // the cycle's bounds, per level
  record_fields(quasistatic ? o.newton : defaults.newton, p);
  record_fields(quasistatic ? o.automatic : defaults.automatic, p);
  record_fields(quasistatic ? o.minimize : defaults.minimize, p);
  return p;
}

namespace {

// Schema 1 -> 2. The parameters schema 1 did not record, at their values then: the
// ones no option could set (their defaults, as today), and
//   imax_down_contraction  0 (before it existed: inertia_down both ways);
//   newton_rotation_bound  1 for a frictional newton or auto cycle (before it was a
//                          parameter Newton bounded rotations as translations).
nlohmann::json upgrade_from_schema1(const nlohmann::json& was) {
  CycleOptions then;
  then.solver = solver_kind_from_string(was.value("solver", std::string("dem")));
  then.friction = was.value("mu", then.friction);
  then.inertia_down_contraction = 0.0;
  if (then.solver != SolverKind::Dem && then.friction > 0.0) then.newton.rotation_step_bound = 1.0;
  nlohmann::json now = cycle_parameters(then, was.value("p0", 0.0), was.value("input_digest", ""));
  // Keys renamed to the fields' keywords; the negated flags record the flag's state.
  const std::vector<std::pair<std::string, std::string>> renamed = {
      {"switch_tol_force", "switch_tol"}};
  const std::vector<std::pair<std::string, std::string>> negated = {
      {"auto_minimizer_first", "auto_dem_first"},
      {"inexact", "exact_linear_solves"},
      {"reuse_factors", "fresh_factors"},
      {"single_precision_preconditioner", "double_precision_preconditioner"},
      {"carry_switch_tol", "fixed_switch_tol"}};
  for (auto it = was.begin(); it != was.end(); ++it) {
    std::string key = it.key();
    nlohmann::json value = it.value();
    for (const auto& [old_key, new_key] : renamed)
      if (key == old_key) key = new_key;
    for (const auto& [old_key, new_key] : negated)
      if (key == old_key && value.is_boolean()) {
        key = new_key;
        value = !value.get<bool>();
      }
    now[key] = value;
  }
  return now;
}

// Schema 2 -> 3: the equilibrium criteria's reading (--criteria) became a parameter;
// before, every run judged by the strict one. (Schema 3 also moved the per-level arrays
// out of summary.json: the carried switch tolerances into the table's next_switch_tol
// column, legacy_switch_tolerances.)
nlohmann::json upgrade_from_schema2(const nlohmann::json& was) {
  nlohmann::json now = was;
  if (!now.contains("criteria")) now["criteria"] = to_string(CriteriaMode::Strict);
  return now;
}

}  // namespace

nlohmann::json upgrade_cycle_parameters(const nlohmann::json& was, int schema) {
  switch (schema) {
    case 1: return upgrade_from_schema1(was);
    case 2: return upgrade_from_schema2(was);
    default:
      throw InputError("summary.json schema " + std::to_string(schema) + " is not one this "
                       "granpack reads (1 to " + std::to_string(kCycleSchema) + ")");
  }
}

nlohmann::json current_cycle_parameters(const nlohmann::json& summary) {
  if (!summary.is_object()) throw InputError("summary.json is not a JSON object");
  const nlohmann::json& number = summary.contains("schema") ? summary["schema"] : nlohmann::json(1);
  if (!number.is_number_integer() || number < 1 || number > kCycleSchema)
    throw InputError("summary.json schema " + excerpt(number.dump()) + " is not one this granpack "
                     "reads (1 to " + std::to_string(kCycleSchema) + ")");
  const nlohmann::json& p = summary.contains("parameters") ? summary["parameters"] : nlohmann::json::object();
  if (!p.is_object()) throw InputError("summary.json \"parameters\" is not a JSON object");
  try {  // a value of another type than granpack writes (a hand-edited file)
    nlohmann::json now = p;
    for (int s = number.get<int>(); s < kCycleSchema; ++s) now = upgrade_cycle_parameters(now, s);
    return now;
  } catch (const nlohmann::json::exception& e) {
    throw InputError("summary.json \"parameters\": " + excerpt(e.what(), 200));
  }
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

namespace {

// The files of a cycle directory (cycle_run.hpp).
struct CycleFiles {
  fs::path dir, states, csv, summary;
  explicit CycleFiles(const std::string& out)
      : dir(out), states(dir / "states"), csv(dir / "cycle.csv"), summary(dir / "summary.json") {}
  fs::path state(std::size_t level, const char* suffix = "") const {
    return states / state_name(static_cast<int>(level), suffix);
  }
};

// A directory started before must have the same parameters (its summary.json's, upgraded
// to the current schema): else InputError naming each one that differs.
void require_same_parameters(const CycleFiles& files, const nlohmann::json& params) {
  if (fs::exists(files.csv) && !fs::exists(files.summary))
    throw InputError(files.dir.string() + " has a cycle.csv but no summary.json: its "
                     "parameters cannot be checked; use another --out");
  if (!fs::exists(files.summary)) return;
  const nlohmann::json summary = read_json_file(files.summary.string());
  nlohmann::json was;
  try {
    was = current_cycle_parameters(summary);
  } catch (const InputError& e) {  // "summary.json ...": say which one
    throw InputError(files.dir.string() + "/" + e.what());
  }
  std::string diff;
  for (auto it = params.begin(); it != params.end(); ++it) {
    if (was.contains(it.key()) && was[it.key()] == it.value()) continue;
    diff += (diff.empty() ? "" : "; ") + it.key() + " = " +
            (was.contains(it.key()) ? was[it.key()].dump() : std::string("(none)")) + " in " +
            files.dir.string() + ", " + it.value().dump() + " now";
  }
  if (!diff.empty())
    throw InputError(files.dir.string() + " holds a cycle run with other parameters (" + diff +
                     "): run with the same input and options to resume, or use another --out");
}

// The switch tolerances a summary.json of schema 1 or 2 carries from its finished levels
// (its "switch_tol" array; schema 3 keeps them in the table's next_switch_tol column).
std::vector<double> legacy_switch_tolerances(const nlohmann::json& summary) {
  std::vector<double> carried;
  const bool old = summary.is_object() && (!summary.contains("schema") ||
                                           (summary["schema"].is_number() && summary["schema"] < 3));
  if (old && summary.contains("switch_tol") && summary["switch_tol"].is_array())
    for (const auto& v : summary["switch_tol"])
      if (v.is_number()) carried.push_back(v.get<double>());
  return carried;
}

// Delta Phi_irr(P) and Delta w~_ext (eq. 14) of a complete cycle into the summary: the up
// branch, and the down branch with the Pmax level it starts from.
void add_irreversibility(nlohmann::json& s, const std::vector<nlohmann::json>& rows,
                         double modulus) {
  std::vector<BranchPoint> up, down;
  for (const auto& r : rows) {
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

// The finished levels of a cycle directory: their table rows, auto's switch tolerance
// carried from each among them (column next_switch_tol, so that a resumed run makes the
// same choices). Writes the table and the summary.
class CycleRecord {
 public:
  CycleRecord(const CycleRunOptions& ro, const CycleFiles& files,
              std::vector<CycleLevel> levels, nlohmann::json params, double modulus)
      : ro_(ro), files_(files), levels_(std::move(levels)), params_(std::move(params)),
        modulus_(modulus) {}

  // Consecutive rows from level 0 of the pressures of this cycle whose state file exists;
  // a row of an older table takes its carried tolerance from the old summary.json.
  void read_finished() {
    if (!fs::exists(files_.csv)) return;
    const std::vector<double> legacy =
        fs::exists(files_.summary) ? legacy_switch_tolerances(read_json_file(files_.summary.string()))
                                   : std::vector<double>();
    for (auto f : read_cycle_table(files_.csv.string())) {
      const std::size_t k = lines_.size();
      if (k >= levels_.size() || !same_level(f, levels_[k]) || !fs::exists(files_.state(k))) break;
      if (f.back().empty()) f.back() = k < legacy.size() ? exact(legacy[k]) : exact(0.0);
      std::string line;
      for (const auto& field : f) line += (line.empty() ? "" : ",") + field;
      lines_.push_back(line);
      rows_.push_back(fields_json(f));
    }
  }

  int done() const { return static_cast<int>(lines_.size()); }
  bool complete() const { return lines_.size() == levels_.size(); }
  // The switch tolerance auto starts level k with (0: AutoOptions' own).
  double carried_to(int k) const {
    const bool carry = ro_.cycle.solver == SolverKind::Auto && ro_.cycle.carry_switch_tolerance &&
                       k > 0 && levels_[k - 1].branch == levels_[k].branch &&
                       static_cast<int>(rows_.size()) >= k;
    return carry ? rows_[k - 1]["next_switch_tol"].get<double>() : 0.0;
  }

  // A finished level: its row (with the tolerance it carries), then the summary.
  void add(const CycleRow& row) {
    lines_.push_back(format_cycle_row(row));
    rows_.push_back(fields_json(split_csv(lines_.back())));
    write_table();
    write_summary(complete() ? "complete" : "running", "");
  }

  void write_table() const {
    std::string text = header_line() + "\n";
    for (const auto& l : lines_) text += l + "\n";
    write_text_atomic(files_.csv.string(), text);
  }

  // Finished levels whose network collapsed (CycleRunOptions::collapse_stress_ratio).
  std::vector<int> collapses() const {
    std::vector<int> levels;
    for (const auto& r : rows_)
      if (r["min_stress_ratio"].is_number() &&
          r["min_stress_ratio"].get<double>() < ro_.collapse_stress_ratio)
        levels.push_back(r["level"].get<int>());
    return levels;
  }

  void write_summary(const std::string& status, const std::string& message) const {
    nlohmann::json s;
    s["format"] = "granpack-cycle 1";
    s["schema"] = kCycleSchema;
    s["input"] = ro_.input;
    s["parameters"] = params_;
    s["levels_total"] = static_cast<int>(levels_.size());
    s["levels_done"] = done();
    s["complete"] = complete();
    s["status"] = status;
    s["message"] = message;
    add_results(s);
    write_text_atomic(files_.summary.string(), s.dump(2) + "\n");
  }

 private:
  static bool same_level(const std::vector<std::string>& f, const CycleLevel& level) {
    return std::atoi(f[0].c_str()) == level.index && f[1] == to_string(level.branch) &&
           std::fabs(std::strtod(f[2].c_str(), nullptr) - level.pressure) <= 1e-9 * level.pressure;
  }

  // Totals, collapses, the first, top and last rows, and a complete cycle's changes.
  void add_results(nlohmann::json& s) const {
    long steps = 0;
    double wall = 0.0;
    for (const auto& r : rows_) {
      steps += r["steps"].get<long>();
      wall += r["wall_seconds"].get<double>();
    }
    s["total_steps"] = steps;
    s["total_wall_seconds"] = wall;
    s["collapse_stress_ratio"] = ro_.collapse_stress_ratio;
    s["collapses"] = collapses();
    s["initial"] = rows_.empty() ? nlohmann::json() : rows_.front();
    const std::size_t top = levels_.size() / 2;  // index of the Pmax level
    s["top"] = rows_.size() > top ? rows_[top] : nlohmann::json();
    const bool whole = complete();
    s["final"] = whole ? rows_.back() : nlohmann::json();
    s["delta_phi_cycle"] = whole ? nlohmann::json(rows_.back()["phi"].get<double>() -
                                                  rows_.front()["phi"].get<double>())
                                 : nlohmann::json();
    s["delta_phi_irr"] = nlohmann::json();
    s["delta_w_ext"] = nlohmann::json();
    if (whole && levels_.size() >= 3) add_irreversibility(s, rows_, modulus_);
  }

  const CycleRunOptions& ro_;
  const CycleFiles& files_;
  const std::vector<CycleLevel> levels_;
  const nlohmann::json params_;
  const double modulus_;  // E~ of eq. (14), Pa
  std::vector<std::string> lines_;
  std::vector<nlohmann::json> rows_;
};

// The run ends early (interrupted, or a level short of equilibrium).
CycleRunResult stop_run(CycleRunResult result, Termination termination, std::string message,
                        const CycleRecord& record) {
  result.termination = termination;
  result.message = std::move(message);
  record.write_summary(to_string(termination), result.message);
  result.collapses = record.collapses();
  return result;
}


// The levels from `first` on, each relaxed from the state of the one before; the first
// level past the grains' elastic limit is warned about once (eqs. 8-9).
CycleRunResult run_levels(const CycleRunOptions& ro, const CycleFiles& files,
                          const std::vector<CycleLevel>& levels, CycleRecord& record,
                          Packing packing, CycleRunResult result) {
  const CycleOptions& o = ro.cycle;
  const int n_levels = static_cast<int>(levels.size());
  std::error_code ec;
  bool warned = false;
  for (int k = record.done(); k < n_levels; ++k) {
    const CycleLevel& level = levels[k];
    if (o.dem.interrupted && o.dem.interrupted())
      return stop_run(result, Termination::Interrupted,
                      "interrupted before level " + std::to_string(k), record);
    if (ro.on_level_start) ro.on_level_start(level, n_levels);
    LevelOutcome out = run_level(packing, level, o, record.carried_to(k));
    if (!out.summary.equilibrium()) {
      if (out.summary.termination != Termination::NumericalFailure)  // a state to look at
        write_state(packing, files.state(k, "-unfinished").string());
      return stop_run(result, out.summary.termination,
                      "level " + std::to_string(k) + " (P = " + fmt(level.pressure) +
                          " Pa): " + out.summary.message,
                      record);
    }
    if (!warned && ro.on_warning) {
      if (ro.elastic_limit > 0.0) packing.material.max_shear_stress = ro.elastic_limit;
      const std::string w = elastic_limit_warning(
          packing, contact_stress_peak(packing, compute_static_forces(packing)));
      if (!w.empty()) ro.on_warning("level " + std::to_string(k) + ": " + w);
      warned = !w.empty();
    }
    write_state(packing, files.state(k).string());
    if (ro.vtu) write_level_vtu(packing, files.dir / "vtu", k, n_levels);
    fs::remove(files.state(k, "-unfinished"), ec);
    out.row.next_switch_tol = next_switch_tolerance(
        out.summary, o.automatic.switch_tol_force, o.dem.criteria.tol_force, o.automatic.retry_factor);
    record.add(out.row);
    result.rows_run.push_back(out.row);
    result.levels_done = k + 1;
    if (ro.on_level_done) ro.on_level_done(out.row, out.summary.message, n_levels);
    packing = read_state(files.state(k).string());  // from the file, as a resumed run would
  }
  result.termination = Termination::Converged;
  result.message = result.levels_resumed == n_levels ? "cycle already complete" : "cycle complete";
  result.collapses = record.collapses();
  return result;
}

}  // namespace

CycleRunResult run_cycle(const CycleRunOptions& ro) {
  const CycleOptions& o = ro.cycle;
  o.validate();
  check_fields(ro, "CycleRunOptions");
  if (ro.out_dir.empty()) throw InputError("out: the cycle needs an output directory");
  Packing input = read_state(ro.input);
  const double p0 = o.initial_pressure > 0.0 ? o.initial_pressure : input.pressure;
  if (!(p0 > 0.0)) throw InputError(ro.input + " records no pressure: give P0 (--pmin)");
  const std::vector<CycleLevel> levels = cycle_levels(p0, o.max_pressure, o.factor);
  const int n_levels = static_cast<int>(levels.size());
  const nlohmann::json params = cycle_parameters(o, p0, file_digest(ro.input));

  const CycleFiles files(ro.out_dir);
  std::error_code ec;
  fs::create_directories(files.states, ec);
  if (ec) throw InputError("cannot create " + files.states.string() + ": " + ec.message());
  require_same_parameters(files, params);
  CycleRecord record(ro, files, levels, params, input.material.effective_modulus());
  record.read_finished();

  CycleRunResult result;
  result.levels_total = n_levels;
  result.levels_resumed = result.levels_done = record.done();
  record.write_table();  // drops rows of levels no longer finished (state file deleted)
  record.write_summary(record.complete() ? "complete" : "running", "");

  // An error on the way (a state that cannot be read back or written, a full disk)
  // leaves summary.json saying so: status "failed" and the message.
  try {
    Packing packing = record.done() == 0 ? std::move(input)
                                         : read_state(files.state(record.done() - 1).string());
    return run_levels(ro, files, levels, record, std::move(packing), result);
  } catch (const std::exception& e) {
    record.write_summary("failed", e.what());
    throw;
  }
}

std::vector<double> resume_summary(const std::string& summary_path, const nlohmann::json& params,
                                   const CycleOptions& options) {
  const CycleFiles files(fs::path(summary_path).parent_path().string());
  require_same_parameters(files, params);
  return legacy_switch_tolerances(read_json_file(summary_path));
}

}  // namespace granpack
