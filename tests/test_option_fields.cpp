// The field lists of the Options structs (model/option_fields.hpp): one range check per
// field with a message that names the struct, the field, the value and the range; NaN and
// infinity refused; keywords unique within a command; the command-line words give the
// same values back; summary.json's schema 1 parameters upgrade to today's keys.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <set>

#include "io/json_file.hpp"
#include "model/errors.hpp"
#include "model/option_fields.hpp"
#include "protocol/cycle_run.hpp"

using namespace granpack;

namespace {

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Every keyword of the structs a cycle command reads.
std::vector<std::string> cycle_keywords() {
  std::vector<std::string> names;
  auto collect = [&names](const FieldInfo& f, const auto&) { names.push_back(f.name); };
  CycleRunOptions run;
  CycleRunOptions::for_each_field(run, collect);
  CycleOptions::for_each_field(run.cycle, collect);
  EquilibriumCriteria::for_each_field(run.cycle.dem.criteria, collect);
  DemOptions::for_each_field(run.cycle.dem, collect);
  NewtonOptions::for_each_field(run.cycle.newton, collect);
  AutoOptions::for_each_field(run.cycle.automatic, collect);
  MinimizeOptions::for_each_field(run.cycle.minimize, collect);
  return names;
}

}  // namespace

TEST_CASE("option fields: ranges refuse NaN, infinity and the open ends") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const FieldRange unit = open_range(0.0, 1.0);
  CHECK(unit.contains(0.5));
  CHECK_FALSE(unit.contains(0.0));
  CHECK_FALSE(unit.contains(1.0));
  CHECK_FALSE(unit.contains(nan));
  CHECK(closed_range(0.0, 1.0).contains(1.0));
  CHECK_FALSE(above(0.0).contains(inf));
  CHECK_FALSE(at_least(0.0).contains(nan));
  const FieldRange divergence = zero_or(above(1.0));
  CHECK(divergence.contains(0.0));
  CHECK_FALSE(divergence.contains(0.5));
  CHECK(divergence.contains(10.0));
  CHECK(divergence.describe("x") == "x = 0 or 1 < x");
}

TEST_CASE("option fields: validate() names the struct, the field, the value and the range") {
  NewtonOptions n;
  n.tol_force = 2.0;
  CHECK(message_of([&] { n.validate(); }) ==
        "NewtonOptions::newton_tol = 2. Violated constraint: 0 < newton_tol < 1.");
  n.tol_force = std::numeric_limits<double>::quiet_NaN();
  CHECK(message_of([&] { n.validate(); }).find("newton_tol = nan") != std::string::npos);
  n.tol_force = 1e-10;
  n.divergence_ratio = 0.5;
  CHECK(message_of([&] { n.validate(); }) ==
        "NewtonOptions::newton_divergence = 0.5. Violated constraint: newton_divergence = 0 or "
        "1 < newton_divergence.");
  n.divergence_ratio = 0.0;  // off
  CHECK(message_of([&] { n.validate(); }).empty());
  DemOptions d;
  d.pressure = 1e4;
  d.time_step_fraction = std::numeric_limits<double>::infinity();
  CHECK(message_of([&] { d.validate(); }).find("DemOptions::dt_fraction = inf") == 0);
  CycleOptions c;
  c.automatic.switch_tol_force = 1.0;
  CHECK(message_of([&] { c.validate(); }).find("AutoOptions::switch_tol = 1.") == 0);
}

TEST_CASE("option fields: the keywords of a cycle's options are unique") {
  const std::vector<std::string> names = cycle_keywords();
  const std::set<std::string> unique(names.begin(), names.end());
  CHECK(unique.size() == names.size());
  CHECK(unique.count("newton_tol") == 1);
  CHECK(unique.count("tol_force") == 1);
}

TEST_CASE("option fields: the words of a struct give its values back exactly") {
  NewtonOptions n;
  n.tol_force = 0.1 + 0.2;  // not a short decimal
  n.inexact = false;
  n.linear_solver = LinearSolverKind::Umfpack;
  const std::vector<std::string> w = field_words(n);
  auto value_after = [&w](const std::string& flag) {
    for (std::size_t k = 0; k + 1 < w.size(); ++k)
      if (w[k] == flag) return w[k + 1];
    return std::string();
  };
  CHECK(std::strtod(value_after("--newton-tol").c_str(), nullptr) == 0.1 + 0.2);
  CHECK(value_after("--linear-solver") == "umfpack");
  CHECK(std::count(w.begin(), w.end(), "--exact-linear-solves") == 1);  // flag sets false
  CHECK(std::count(w.begin(), w.end(), "--fresh-factors") == 0);        // default: not given
  CHECK(std::count(w.begin(), w.end(), "--newton-max-iterations") == 0);  // not a CLI option
}

TEST_CASE("cycle parameters: a schema 1 summary upgrades to today's record") {
  // The fixture's summary.json was written before the field lists (tests/cli/resume_fixtures.sh).
  const nlohmann::json old =
      read_json_file(std::string(GRANPACK_TEST_DATA) + "/resume/cycle-auto/summary.json");
  REQUIRE_FALSE(old.contains("schema"));
  CHECK(old["parameters"].contains("switch_tol_force"));
  CycleOptions auto_cycle;
  auto_cycle.solver = SolverKind::Auto;
  auto_cycle.max_pressure = 1e5;  // the fixture's --pmax
  const nlohmann::json now = cycle_parameters(auto_cycle, old["parameters"]["p0"].get<double>(),
                                              old["parameters"]["input_digest"]);
  CHECK(current_cycle_parameters(old) == now);

  // Parameters recorded later take their values from before: an auto cycle with friction
  // bounded rotations as translations, the down branch had one inertia bound.
  nlohmann::json older = old;
  older["parameters"].erase("newton_rotation_bound");
  older["parameters"].erase("imax_down_contraction");
  const nlohmann::json upgraded = current_cycle_parameters(older);
  CHECK(upgraded["newton_rotation_bound"] == 1.0);
  CHECK(upgraded["imax_down_contraction"] == 0.0);
  older["parameters"]["solver"] = "dem";
  CHECK(current_cycle_parameters(older)["newton_rotation_bound"] == 100.0);

  nlohmann::json future = old;
  future["schema"] = kCycleSchema + 1;
  CHECK_THROWS_AS(current_cycle_parameters(future), InputError);
  // Summaries of another shape than granpack writes (a hand-edited file; tests/fuzz, the
  // cycle_json harness): an InputError, never nlohmann's type_error nor an out-of-range
  // conversion of the schema number.
  for (const char* text : {R"([1, 2, {"parameters": null}])", R"({"schema": "x"})",
                           R"({"schema": 1e300})", R"({"schema": 2.5})", R"({"parameters": 3})",
                           R"({"parameters": {"solver": 3}})", R"({"parameters": {"mu": "x"}})"})
    CHECK_THROWS_AS(current_cycle_parameters(nlohmann::json::parse(text)), InputError);
}
