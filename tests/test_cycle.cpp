// The pressure cycle (solvers/protocol/pressure_cycle, cycle_run): levels, the table and
// summary as documented in docs/cycle.md, resume, and the reversibility of an elastic
// lattice.
#include <doctest/doctest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analysis/cycle_irreversibility.hpp"
#include "approx.hpp"
#include "io/state_io.hpp"
#include "lattice.hpp"
#include "model/errors.hpp"
#include "protocol/cycle_run.hpp"
#include "protocol/preparation.hpp"

using namespace granpack;
using granpack::test::rel;
namespace fs = std::filesystem;

namespace {

// A frictionless FCC lattice with a small overlap: under isotropic pressure every grain
// stays balanced by symmetry, the motion is purely affine, nothing rearranges.
Packing lattice_state() {
  const double a = 1e-3;
  Packing p = test::fcc_lattice(2, a, a * (1.0 - 1e-5));
  p.material.friction = 0.0;
  p.pressure = 1e4;
  return p;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("granpack-test-cycle-" + name + "-" +
                                                  std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The table's lines without the wall_seconds field (the only one that differs between
// identical runs).
std::vector<std::string> table_without_wall(const fs::path& csv) {
  const auto& cols = cycle_columns();
  const std::size_t wall = std::find(cols.begin(), cols.end(), "wall_seconds") - cols.begin();
  std::vector<std::string> out;
  std::ifstream in(csv);
  std::string line;
  while (std::getline(in, line)) {
    std::string kept, field;
    std::stringstream ss(line);
    for (std::size_t c = 0; std::getline(ss, field, ','); ++c)
      if (c != wall) kept += field + ",";
    out.push_back(kept);
  }
  return out;
}

CycleOptions lattice_cycle_options() {
  CycleOptions o;
  o.max_pressure = 1e6;
  o.friction = 0.0;
  o.dem.criteria.tol_force = 1e-9;  // tight: see the Delta Phi bound below
  o.dem.criteria.tol_energy = 1e-14;
  o.dem.max_steps = 2'000'000;
  return o;
}

}  // namespace

TEST_CASE("cycle: levels go up by the factor to Pmax and back down at the same pressures") {
  const auto levels = cycle_levels(1e4, 1e8, std::sqrt(10.0));
  REQUIRE(levels.size() == 17);
  CHECK(levels[0].pressure == 1e4);
  CHECK(levels[8].pressure == 1e8);  // snapped exactly
  CHECK(levels[16].pressure == 1e4);
  for (int k = 0; k < 17; ++k) {
    CHECK(levels[k].index == k);
    CHECK(levels[k].branch == (k <= 8 ? Branch::Up : Branch::Down));
  }
  for (int k = 0; k < 8; ++k) {
    CHECK(levels[16 - k].pressure == levels[k].pressure);
    CHECK(levels[k + 1].pressure == rel(levels[k].pressure * std::sqrt(10.0), 1e-12));
  }
  // A factor that misses Pmax: Pmax is added as a shorter last step.
  const auto off = cycle_levels(1e4, 1e8, 3.1623);
  REQUIRE(off.size() == 17);
  CHECK(off[8].pressure == 1e8);
  CHECK(off[7].pressure == rel(1e4 * std::pow(3.1623, 7), 1e-12));
  // A pmax typed to 6 digits is the grid level it rounds (no near-duplicate level).
  const auto short_cycle = cycle_levels(1e4, 3.16228e5, std::sqrt(10.0));
  REQUIRE(short_cycle.size() == 7);
  CHECK(short_cycle[3].pressure == 3.16228e5);
  CHECK(short_cycle[4].pressure == rel(1e5, 1e-12));
  // P0 = Pmax: one level.
  CHECK(cycle_levels(1e4, 1e4, 3.0).size() == 1);
  CHECK_THROWS_AS(cycle_levels(1e5, 1e4, 3.0), InputError);
  CHECK_THROWS_AS(cycle_levels(1e4, 1e5, 1.0), InputError);
  CHECK_THROWS_AS(cycle_levels(0.0, 1e5, 3.0), InputError);
}

TEST_CASE("cycle: options are validated") {
  CycleOptions o;
  CHECK_NOTHROW(o.validate());
  o.inertia_down = 0.0;
  CHECK_THROWS_AS(o.validate(), InputError);
  o = CycleOptions{};
  o.friction = -0.1;
  CHECK_THROWS_AS(o.validate(), InputError);
  o = CycleOptions{};
  o.factor = 0.5;
  CHECK_THROWS_AS(o.validate(), InputError);
  o = CycleOptions{};
  o.inertia_down_contraction = -1e-3;
  CHECK_THROWS_AS(o.validate(), InputError);
  o.inertia_down_contraction = 2.0;
  CHECK_THROWS_AS(o.validate(), InputError);
}

TEST_CASE("cycle: the down branch's contraction bound applies to down levels only") {
  CycleOptions o;
  CHECK(o.inertia_down_contraction == 1e-3);  // the default: the paper's compression bound
  o.inertia_up = 1e-3;
  o.inertia_down = 1e-5;
  o.inertia_down_contraction = 2e-3;
  const RelaxOptions up = level_relax_options(o, {1, Branch::Up, 1e5});
  const RelaxOptions down = level_relax_options(o, {3, Branch::Down, 1e4});
  CHECK(up.dem.inertia_max == 1e-3);
  CHECK(up.dem.inertia_max_contraction == 0.0);  // inertia_up both ways
  CHECK(down.dem.inertia_max == 1e-5);
  CHECK(down.dem.inertia_max_contraction == 2e-3);
  CHECK(cycle_parameters(o, 1e3, "0")["imax_down_contraction"] == 2e-3);
  o.inertia_down_contraction = 0.0;  // both ways, as before 2026-12-21
  CHECK(level_relax_options(o, {3, Branch::Down, 1e4}).dem.inertia_max_contraction == 0.0);
  CHECK(cycle_parameters(o, 1e3, "0")["imax_down_contraction"] == 0.0);
}

TEST_CASE("cycle: table columns are exactly the documented ones") {
  const std::vector<std::string> expected = {
      "level", "branch", "pressure", "kappa", "phi", "z", "z_star", "x0",
      "Z2", "M1", "M2", "w_tilde", "Z53_tilde", "max_force_residual", "steps",
      "wall_seconds", "dem_steps", "iterations", "factorizations", "krylov_iterations",
      "newton_attempts", "min_stress_ratio", "next_switch_tol"};
  CHECK(cycle_columns() == expected);
  CycleRow r;
  r.level = {3, Branch::Down, 31622.77};
  r.steps = 42;
  r.wall_seconds = 1.5;
  r.dem_steps = 30;
  r.iterations = 12;
  r.factorizations = 2;
  r.krylov_iterations = 57;
  r.newton_attempts = 1;
  std::string line = format_cycle_row(r);
  CHECK(line.rfind("3,down,31622.77,", 0) == 0);
  CHECK(std::count(line.begin(), line.end(), ',') == 22);
  auto ends_with = [&](const std::string& tail) {
    return line.size() >= tail.size() &&
           line.compare(line.size() - tail.size(), tail.size(), tail) == 0;
  };
  CHECK(ends_with(",42,1.500,30,12,2,57,1,,0.0"));  // min_stress_ratio NaN: not recorded
  r.min_stress_ratio = 2.5e-4;
  line = format_cycle_row(r);
  CHECK(ends_with(",42,1.500,30,12,2,57,1,0.00025,0.0"));
  // Costs not recorded (-1) are empty fields.
  r.krylov_iterations = -1;
  line = format_cycle_row(r);
  CHECK(ends_with(",42,1.500,30,12,2,,1,0.00025,0.0"));
  // The carried switch tolerance reads back as the same double (a resumed run reuses it).
  r.next_switch_tol = 0.1 + 0.2;
  line = format_cycle_row(r);
  CHECK(std::strtod(line.substr(line.rfind(',') + 1).c_str(), nullptr) == 0.1 + 0.2);
}

TEST_CASE("cycle: an elastic frictionless lattice cycle is reversible, Delta Phi_irr = 0") {
  const fs::path dir = fresh_dir("lattice");
  write_state(lattice_state(), (dir / "init.gps").string());
  CycleRunOptions ro;
  ro.input = (dir / "init.gps").string();
  ro.out_dir = (dir / "out").string();
  ro.cycle = lattice_cycle_options();
  const CycleRunResult r = run_cycle(ro);
  REQUIRE(r.termination == Termination::Converged);
  REQUIRE(r.rows_run.size() == 9);  // 1e4 ... 1e6 ... 1e4 in steps of sqrt(10)
  std::vector<BranchPoint> up, down;
  for (const CycleRow& row : r.rows_run) {
    CHECK(row.max_force_residual < 1e-9);
    CHECK(row.z == rel(12.0, 1e-12));  // every FCC contact carries force at every level
    (row.level.branch == Branch::Up ? up : down).push_back({row.level.pressure, row.phi});
  }
  down.push_back(up.back());  // the top state belongs to both branches
  const CycleIrreversibility irr =
      cycle_irreversibility(up, down, lattice_state().material.effective_modulus());
  REQUIRE(irr.points.size() == 5);
  for (const PhiDifference& d : irr.points) {
    CHECK(!d.interpolated);
    // Phi at pressure P is fixed by the stress criterion |sigma - P|/P < eps_F: with
    // P ~ (h/a)^(3/2) and Phi ~ (1 - h/a)^(-3), |dPhi| <= 2 (h/a) eps_F Phi ~ 1e-12 at
    // 1e6 Pa (h/a ~ 1e-3) for eps_F = 1e-9: Delta Phi_irr is zero to that resolution.
    CHECK(std::fabs(d.delta_phi) < 2e-12);
  }
  // Delta w~_ext against the energy scale of the cycle, (pi/6) Pmax / (E~ Phi^2) ~ 1e-5.
  const double scale = (M_PI / 6.0) * 1e6 / (lattice_state().material.effective_modulus() *
                                             up.back().phi * up.back().phi);
  CHECK(std::fabs(irr.delta_w_ext) < 1e-11 * scale);
  for (const PhiDifference& d : irr.points) MESSAGE("P ", d.pressure, " dphi ", d.delta_phi);
  // Phi grows with P on the way up (the lattice is compressed).
  for (std::size_t k = 1; k < up.size(); ++k) CHECK(up[k].phi > up[k - 1].phi);
  fs::remove_all(dir);
}

TEST_CASE("cycle: directory output, summary keys, resume and refusal of other parameters") {
  const fs::path dir = fresh_dir("resume");
  write_state(lattice_state(), (dir / "init.gps").string());
  CycleRunOptions ro;
  ro.input = (dir / "init.gps").string();
  ro.out_dir = (dir / "full").string();
  ro.cycle = lattice_cycle_options();
  ro.cycle.max_pressure = 1e5;
  REQUIRE(run_cycle(ro).termination == Termination::Converged);

  const fs::path full = dir / "full";
  for (int k = 0; k < 5; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "level-%03d.gps", k);
    CHECK(fs::exists(full / "states" / name));
  }
  const auto table = table_without_wall(full / "cycle.csv");
  REQUIRE(table.size() == 6);  // header + 5 levels
  const nlohmann::json s = nlohmann::json::parse(slurp(full / "summary.json"));
  for (const char* key :
       {"format", "input", "parameters", "levels_total", "levels_done", "complete", "status",
        "message", "total_steps", "total_wall_seconds", "initial", "top", "final",
        "delta_phi_cycle", "delta_phi_irr", "delta_w_ext"})
    CHECK_MESSAGE(s.contains(key), key);
  // Per-level data is the table's (issue 28: summary.json stays small).
  CHECK(s["schema"] == 3);
  for (const char* key : {"switch_tol", "pressures", "branches"}) CHECK_MESSAGE(!s.contains(key), key);
  CHECK(s["levels_total"] == 5);
  CHECK(s["levels_done"] == 5);
  CHECK(s["complete"] == true);
  CHECK(s["status"] == "complete");
  CHECK(s["top"]["pressure"] == 1e5);
  // Delta Phi_irr at the three up-branch pressures (zero at Pmax, where both branches meet).
  REQUIRE(s["delta_phi_irr"].size() == 3);
  CHECK(s["delta_phi_irr"][2]["pressure"] == 1e5);
  CHECK(s["delta_phi_irr"][2]["delta_phi"] == 0.0);
  CHECK(s["delta_w_ext"].is_number());
  for (const char* key : {"input_digest", "p0", "pmax", "factor", "imax_up", "imax_down", "mu",
                          "solver", "tol_force", "tol_energy"})
    CHECK_MESSAGE(s["parameters"].contains(key), key);
  CHECK(s["parameters"]["p0"] == 1e4);  // from the input state
  // Per level, the switch tolerance carried to the next (auto; with DEM: one notch above
  // the criteria), in the table's last column.
  const auto rows = read_cycle_table((full / "cycle.csv").string());
  REQUIRE(rows.size() == 5);
  for (const auto& f : rows) CHECK(std::strtod(f.back().c_str(), nullptr) == doctest::Approx(1e-8));

  // Run again: nothing to do, same table.
  CycleRunResult again = run_cycle(ro);
  CHECK(again.levels_resumed == 5);
  CHECK(again.rows_run.empty());
  CHECK(table_without_wall(full / "cycle.csv") == table);

  // Last two levels lost (one row gone, one state file gone): they are redone.
  {
    std::ifstream in(full / "cycle.csv");
    std::string text, line;
    for (int k = 0; k < 5 && std::getline(in, line); ++k) text += line + "\n";  // header + 4
    in.close();
    std::ofstream(full / "cycle.csv") << text;
    fs::remove(full / "states" / "level-003.gps");
  }
  again = run_cycle(ro);
  CHECK(again.levels_resumed == 3);
  CHECK(again.rows_run.size() == 2);
  CHECK(table_without_wall(full / "cycle.csv") == table);
  // Every level records what it cost; DEM: dem_steps = steps, no Newton.
  {
    const auto rows = read_cycle_table((full / "cycle.csv").string());
    const auto& cols = cycle_columns();
    auto at = [&](const std::vector<std::string>& f, const char* name) {
      return f[std::find(cols.begin(), cols.end(), name) - cols.begin()];
    };
    for (const auto& f : rows) {
      CHECK(at(f, "dem_steps") == at(f, "steps"));
      CHECK(at(f, "iterations") == "0");
      CHECK(at(f, "factorizations") == "0");
      CHECK(at(f, "newton_attempts") == "0");
    }
  }

  const std::string full_text = slurp(full / "cycle.csv");
  const auto& columns = cycle_columns();
  auto column = [&](const char* name) {
    return static_cast<std::size_t>(std::find(columns.begin(), columns.end(), name) -
                                    columns.begin());
  };
  // The table cut to its first `width` columns, header + levels 0-3, and level 3 made
  // unfinished: the table of an older granpack, to be resumed.
  auto cut_table = [&](std::size_t width) {
    std::ifstream in(full / "cycle.csv");
    std::string text, line;
    for (int k = 0; k < 5 && std::getline(in, line); ++k) {
      std::size_t cut = 0;
      for (std::size_t c = 0; c < width; ++c) cut = line.find(',', cut) + 1;
      text += line.substr(0, cut - 1) + "\n";
    }
    in.close();
    std::ofstream(full / "cycle.csv") << text;
    fs::remove(full / "states" / "level-003.gps");
  };
  // A table from before the cost columns (written up to 2026-12-20): resumed; its rows
  // keep their fields with the costs empty, the new rows have them.
  cut_table(column("dem_steps"));
  again = run_cycle(ro);
  CHECK(again.levels_resumed == 3);
  {
    const auto rows = read_cycle_table((full / "cycle.csv").string());
    REQUIRE(rows.size() == 5);
    CHECK(rows[0][column("dem_steps")].empty());   // level 0: from the old table, not recorded
    CHECK(!rows[4][column("dem_steps")].empty());  // level 4: run now
    const nlohmann::json s2 = nlohmann::json::parse(slurp(full / "summary.json"));
    CHECK(s2["initial"]["dem_steps"].is_null());
    CHECK(s2["final"]["dem_steps"].is_number());
    CHECK(s2["total_steps"] == s["total_steps"]);
  }
  // A table with the costs but from before min_stress_ratio (up to 2026-12-21).
  std::ofstream(full / "cycle.csv") << full_text;
  REQUIRE(column("min_stress_ratio") + 2 == columns.size());
  cut_table(column("min_stress_ratio"));
  again = run_cycle(ro);
  CHECK(again.levels_resumed == 3);
  {
    const auto rows = read_cycle_table((full / "cycle.csv").string());
    REQUIRE(rows.size() == 5);
    CHECK(!rows[0][column("dem_steps")].empty());
    CHECK(rows[0][column("min_stress_ratio")].empty());
    CHECK(!rows[4][column("min_stress_ratio")].empty());
    const nlohmann::json s2 = nlohmann::json::parse(slurp(full / "summary.json"));
    CHECK(s2["initial"]["min_stress_ratio"].is_null());
    CHECK(s2["collapses"] == nlohmann::json::array());  // a rigid network: none
    CHECK(again.collapses.empty());
  }
  // A table from before next_switch_tol (summary.json schema 2): its rows carry 0 (the
  // default) when the summary has no "switch_tol" array, the new rows their value.
  std::ofstream(full / "cycle.csv") << full_text;
  REQUIRE(column("next_switch_tol") + 1 == columns.size());
  cut_table(column("next_switch_tol"));
  again = run_cycle(ro);
  CHECK(again.levels_resumed == 3);
  {
    const auto rows = read_cycle_table((full / "cycle.csv").string());
    REQUIRE(rows.size() == 5);
    CHECK(rows[0][column("next_switch_tol")] == "0.0");
    CHECK(std::strtod(rows[4][column("next_switch_tol")].c_str(), nullptr) == doctest::Approx(1e-8));
  }
  std::ofstream(full / "cycle.csv") << full_text;  // back to the new table for what follows

  // A directory from before carry_switch_tol was a parameter (schema 1, no number):
  // resumed with its default.
  {
    nlohmann::json old = nlohmann::json::parse(slurp(full / "summary.json"));
    old.erase("schema");
    old["parameters"].erase("fixed_switch_tol");
    std::ofstream(full / "summary.json") << old.dump(2);
  }
  CHECK(run_cycle(ro).levels_resumed == 5);
  CycleRunOptions fixed = ro;  // a DEM cycle: the flag plays no part, the run resumes
  fixed.cycle.carry_switch_tolerance = false;
  CHECK(run_cycle(fixed).levels_resumed == 5);
  {  // nor does the rotation bound, whenever the directory was started
    nlohmann::json old = nlohmann::json::parse(slurp(full / "summary.json"));
    old.erase("schema");
    old["parameters"].erase("newton_rotation_bound");
    std::ofstream(full / "summary.json") << old.dump(2);
  }
  CHECK(run_cycle(ro).levels_resumed == 5);
  {  // from before the down branch's contraction bound (2026-12-21), which bounded both
     // ways: refused with today's default, the message naming it; resumed with 0
    const std::string kept = slurp(full / "summary.json");
    nlohmann::json old = nlohmann::json::parse(kept);
    old.erase("schema");
    old["parameters"].erase("imax_down_contraction");
    std::ofstream(full / "summary.json") << old.dump(2);
    CHECK_THROWS_WITH_AS(run_cycle(ro), doctest::Contains("imax_down_contraction"), InputError);
    CycleRunOptions both_ways = ro;
    both_ways.cycle.inertia_down_contraction = 0.0;
    CHECK(run_cycle(both_ways).levels_resumed == 5);
    std::ofstream(full / "summary.json") << kept;
  }
  CHECK(run_cycle(ro).levels_resumed == 5);

  // Other parameters: refused, the directory is untouched.
  CycleRunOptions other = ro;
  other.cycle.inertia_down = 1e-5;
  CHECK_THROWS_WITH_AS(run_cycle(other), doctest::Contains("imax_down"), InputError);
  CHECK(table_without_wall(full / "cycle.csv") == table);
  fs::remove_all(dir);
}

TEST_CASE("cycle: auto's carried switch tolerance is kept in the table and used on resume") {
  // D, n = 150 (tests/data), 10 -> 100 kPa and back (levels 0-2 up, 3-4 down). The carried values are
  // edited in the table (or, as a schema 2 directory kept them, in summary.json) and the
  // last levels redone: a level on the branch of the one before starts at its value; the
  // first level of a branch does not.
  const fs::path dir = fresh_dir("carry");
  CycleRunOptions ro;
  ro.input = std::string(GRANPACK_TEST_DATA) + "/D-n150-seed4-10kPa.gps";  // as prepared
  ro.out_dir = (dir / "run").string();
  ro.cycle.max_pressure = 1e5;
  ro.cycle.solver = SolverKind::Auto;
  std::map<int, std::string> messages;
  ro.on_level_done = [&](const CycleRow& r, const std::string& m, int) { messages[r.level.index] = m; };
  REQUIRE(run_cycle(ro).termination == Termination::Converged);
  const fs::path run = dir / "run";
  // The first DEM stage of level k, as its message reports it.
  auto first_stage = [&](int k) {
    const std::string& m = messages.at(k);
    const auto at = m.find("to eps_F = ");
    return at == std::string::npos ? std::string() : m.substr(at + 11, m.find(' ', at + 11) - at - 11);
  };
  // The table cut to its rows before `first`, their next_switch_tol (the last column) set
  // to `carried`; `schema2`: the column cut and `carried` in summary.json "switch_tol".
  auto redo_from = [&](int first, const std::vector<double>& carried, bool schema2 = false) {
    REQUIRE(read_cycle_table((run / "cycle.csv").string()).size() == 5);
    std::ifstream in(run / "cycle.csv");
    std::string text, line;
    for (int k = -1; k < first && std::getline(in, line); ++k) {  // header + rows < first
      const std::string kept = line.substr(0, line.rfind(','));
      if (schema2) text += kept + "\n";
      else text += (k < 0 ? line : kept + "," + nlohmann::json(carried[k]).dump()) + "\n";
    }
    in.close();
    std::ofstream(run / "cycle.csv") << text;
    if (schema2) {
      nlohmann::json s = nlohmann::json::parse(slurp(run / "summary.json"));
      s["schema"] = 2;
      s["switch_tol"] = carried;
      std::ofstream(run / "summary.json") << s.dump(2);
    }
    messages.clear();
    REQUIRE(run_cycle(ro).levels_resumed == first);
  };
  redo_from(4, {0.01, 0.01, 0.01, 1e-3, 0.01});  // level 4 follows level 3 on the down branch
  CHECK(first_stage(4) == "0.001");
  redo_from(3, {0.01, 0.01, 1e-3, 1e-3, 0.01});  // level 3 starts the down branch
  CHECK(first_stage(3) == "0.01");
  redo_from(4, {0.01, 0.01, 0.01, 3e-3, 0.01}, true);  // a schema 2 directory
  CHECK(first_stage(4) == "0.003");
  CHECK(read_cycle_table((run / "cycle.csv").string())[3].back() == "0.003");
  // An auto cycle resumed without carrying is another run: refused.
  CycleRunOptions fixed = ro;
  fixed.cycle.carry_switch_tolerance = false;
  CHECK_THROWS_WITH_AS(run_cycle(fixed), doctest::Contains("fixed_switch_tol"), InputError);
  // The quasistatic options are parameters of an auto cycle: another Newton target is
  // another run, refused; a directory from before they were recorded resumes with their
  // defaults.
  CycleRunOptions tighter = ro;
  tighter.cycle.newton.tol_force = 1e-12;
  CHECK_THROWS_WITH_AS(run_cycle(tighter), doctest::Contains("newton_tol"), InputError);
  {
    nlohmann::json s = nlohmann::json::parse(slurp(run / "summary.json"));
    s.erase("schema");  // as a directory of schema 1 would
    for (const char* key : {"newton_tol", "switch_tol", "preconditioner", "increments_per_decade"}) {
      CHECK_MESSAGE(s["parameters"].contains(key), key);
      s["parameters"].erase(key);
    }
    std::ofstream(run / "summary.json") << s.dump(2);
  }
  CHECK(run_cycle(ro).levels_resumed == 5);
  CHECK_THROWS_WITH_AS(run_cycle(tighter), doctest::Contains("newton_tol"), InputError);
  // Before the rotation bound was a parameter, Newton bounded rotations at 1x: such a
  // frictional directory resumes only with that bound, not silently with the new default.
  {
    nlohmann::json s = nlohmann::json::parse(slurp(run / "summary.json"));
    REQUIRE(s["parameters"].contains("newton_rotation_bound"));
    s.erase("schema");
    s["parameters"].erase("newton_rotation_bound");
    std::ofstream(run / "summary.json") << s.dump(2);
  }
  CHECK_THROWS_WITH_AS(run_cycle(ro),
                       doctest::Contains("newton_rotation_bound = 1.0 in "),
                       InputError);
  CycleRunOptions as_then = ro;
  as_then.cycle.newton.rotation_step_bound = 1.0;
  CHECK(run_cycle(as_then).levels_resumed == 5);

  // And they reach every level: level 0 with auto's DEM stage at 3e-3 and a Newton trace.
  CycleOptions c = ro.cycle;
  c.automatic.switch_tol_force = 3e-3;
  int traced = 0;
  c.on_iteration = [&traced](const IterationSummary& it) { traced += it.source == IterationSource::Newton; };
  Packing p = read_state(ro.input);
  const LevelOutcome level0 = run_level(p, cycle_levels(1e4, 1e5, c.factor)[0], c);
  CHECK(level0.summary.equilibrium());
  CHECK_MESSAGE(level0.summary.message.find("to eps_F = 0.003 ") != std::string::npos,
                level0.summary.message);
  CHECK(traced > 0);
  fs::remove_all(dir);
}
