#pragma once
// One list of fields per Options struct (STYLE.md 17; Ceres's solver.cc checks every field
// with one OPTION_* line). Each struct declares its fields once, in a static member
//
//   template <class Self, class Visit> static void for_each_field(Self& options, Visit&& visit);
//
// that calls visit(FieldInfo, member) for every field, in the order of --help. `Self` is
// the struct or const struct, so one list serves reading and writing. The member is a
// double&, int&, long&, std::uint64_t&, bool& or, for an enum, a ChoiceRef. The default
// is the member's initialiser (declared once, beside its paragraph); the list adds the
// field's keyword, one-line meaning, range, option group and whether it is recorded.
//
// The list drives validate() (check_fields), the CLI options (tools/cli/field_options.hpp),
// the command-line words handed to worker processes, and the parameters a cycle records
// in summary.json for resume compatibility (protocol/cycle_run.cpp). A field's keyword is
// its CLI option with '_' for '-' (newton_tol: --newton-tol), the key of summary.json and
// of the Python API.
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

namespace granpack {

// The values a number may take: lo .. hi, each end open or closed; or_zero admits 0 too
// (a "0: off" value outside the range). NaN is never inside; an infinite value only where
// the range reaches it with a closed end (none does today).
struct FieldRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_closed = false, hi_closed = false;
  bool or_zero = false;
  bool integer = false;  // set for int and long members (whole numbers)

  bool contains(double v) const;
  // "0 < newton_tol < 1", "newton_divergence = 0 or 1 < newton_divergence".
  std::string describe(const std::string& name) const;
};

// lo < x < hi, lo <= x <= hi, lo <= x < hi, lo < x <= hi, x > lo, x >= lo.
FieldRange open_range(double lo, double hi);
FieldRange closed_range(double lo, double hi);
FieldRange closed_open_range(double lo, double hi);
FieldRange open_closed_range(double lo, double hi);
FieldRange above(double lo);
FieldRange at_least(double lo);
FieldRange zero_or(FieldRange r);  // r, or exactly 0

// CLI option groups (CLI11 ->group); kBasic: the command's own options, shown first.
inline constexpr const char* kBasic = "";
inline constexpr const char* kNewtonTuning = "Newton tuning";
inline constexpr const char* kAutoStrategy = "Auto strategy";
inline constexpr const char* kDemTuning = "DEM tuning";
inline constexpr const char* kMinimizerTuning = "Minimizer tuning";
inline constexpr const char* kPreparation = "Preparation";
inline constexpr const char* kMaterial = "Material";
inline constexpr const char* kDiagnostics = "Diagnostics";
inline constexpr const char* kDistributions = "Distributions";
inline constexpr const char* kBondOrder = "Bond order";

struct FieldInfo {
  std::string name;     // keyword: the CLI option --name with '-' for '_'
  std::string meaning;  // one line, units included
  std::string group = kBasic;
  FieldRange range;     // numbers
  bool negated = false;       // bool: the flag --name sets the member false (value = !member)
  bool recorded = true;       // changes the result: recorded, and must match on a resume
  bool command_line = true;   // a CLI option (false: set by the program or the Python API)
  char short_name = 0;        // a one-letter CLI alias (-p), or none

  FieldInfo(std::string keyword, std::string one_line)
      : name(std::move(keyword)), meaning(std::move(one_line)) {}
  FieldInfo& in(FieldRange r) { range = r; return *this; }
  FieldInfo& grouped(const char* g) { group = g; return *this; }
  FieldInfo& flag_sets_false() { negated = true; return *this; }
  // A budget or a reporting knob: not recorded, may change on a resume.
  FieldInfo& not_recorded() { recorded = false; return *this; }
  FieldInfo& programmatic() { command_line = false; return *this; }
  FieldInfo& abbreviated(char letter) { short_name = letter; return *this; }
  std::string flag() const;  // "--newton-tol"
  std::string flag_names() const;  // CLI11's names: "-p,--pressure", or flag()
};

// An enum field: its names (as to_string gives them) and how to read and set it.
struct ChoiceRef {
  std::vector<std::string> names;
  std::function<std::string()> get;
  std::function<void(const std::string&)> set;  // throws InputError on a bad name
};

template <class E>
ChoiceRef choice(E& member, std::vector<std::string> names, std::string (*to)(E),
                 E (*from)(const std::string&)) {
  ChoiceRef c;
  c.names = std::move(names);
  c.get = [&member, to] { return to(member); };
  c.set = [&member, from](const std::string& s) { member = from(s); };
  return c;
}
template <class E>
ChoiceRef choice(const E& member, std::vector<std::string> names, std::string (*to)(E),
                 E (*from)(const std::string&)) {
  ChoiceRef c;
  c.names = std::move(names);
  c.get = [&member, to] { return to(member); };
  return c;
}

// Throws InputError "OWNER::NAME = VALUE. Violated constraint: RANGE." unless the range
// holds v.
void check_field(const std::string& owner, const FieldInfo& field, double v);

// The shortest text that reads back as v (0.7, not 0.69999...; 1e-10).
std::string shortest_number(double v);

// check_field on every numeric field of `options` (validate()'s common part).
template <class Options>
void check_fields(const Options& options, const std::string& owner) {
  Options::for_each_field(options, [&owner](const FieldInfo& f, const auto& member) {
    using T = std::decay_t<decltype(member)>;
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>)
      check_field(owner, f, static_cast<double>(member));
  });
}

// A field's value as command-line text: numbers exact (17 significant digits, read back
// to the same double), integers in decimal, choices by name, bools "true"/"false" (the
// member, not the flag).
template <class T>
std::string field_text(const T& member) {
  if constexpr (std::is_same_v<T, bool>) return member ? "true" : "false";
  else if constexpr (std::is_same_v<T, ChoiceRef>) return member.get();
  else if constexpr (std::is_floating_point_v<T>) return shortest_number(member);
  else return std::to_string(member);
}

// The command-line words that give every CLI field of `options` its current value (a
// bool flag only when set); fields named in `skip` are left out.
template <class Options>
std::vector<std::string> field_words(const Options& options,
                                     const std::vector<std::string>& skip = {}) {
  std::vector<std::string> words;
  Options::for_each_field(options, [&](const FieldInfo& f, const auto& member) {
    if (!f.command_line) return;
    for (const auto& s : skip)
      if (s == f.name) return;
    using T = std::decay_t<decltype(member)>;
    if constexpr (std::is_same_v<T, bool>) {
      if (member != f.negated) words.push_back(f.flag());
    } else {
      words.push_back(f.flag());
      words.push_back(field_text(member));
    }
  });
  return words;
}

}  // namespace granpack
