#pragma once
// The CLI options of an Options struct, registered from its field list
// (model/option_fields.hpp): --name (the keyword with '-' for '_'), the one-line meaning,
// the default, the range as CLI11 validator (the field's own check: no second one here),
// and the option group. Bool fields are flags (a negated field's flag sets it false).
// A choice is read in any case (a, A) and handed on as its name.
#include <CLI/CLI.hpp>
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "model/option_fields.hpp"

namespace granpack::cli {

// The CLI11 validator of a numeric field: a number inside the field's range.
CLI::Validator field_validator(const FieldInfo& field);

template <class Options>
void add_fields(CLI::App* sub, Options& options, const std::vector<std::string>& skip = {}) {
  Options::for_each_field(options, [&](const FieldInfo& f, auto&& member) {
    if (!f.command_line) return;
    for (const auto& s : skip)
      if (s == f.name) return;
    using T = std::decay_t<decltype(member)>;
    CLI::Option* opt = nullptr;
    if constexpr (std::is_same_v<T, bool>) {
      bool* target = &member;
      const bool value = !f.negated;
      opt = sub->add_flag_callback(f.flag_names(), [target, value] { *target = value; }, f.meaning);
    } else if constexpr (std::is_same_v<T, ChoiceRef>) {
      auto set = member.set;
      opt = sub->add_option_function<std::string>(
                   f.flag_names(), [set](const std::string& s) { set(s); }, f.meaning)
                ->default_str(member.get())
                ->check(CLI::IsMember(member.names, CLI::ignore_case));
    } else {
      opt = sub->add_option(f.flag_names(), member, f.meaning)->capture_default_str();
      const FieldRange& r = f.range;  // an unbounded field (a seed) has nothing to check
      if (std::isfinite(r.lo) || std::isfinite(r.hi) || r.or_zero) opt->check(field_validator(f));
    }
    if (!f.group.empty()) opt->group(f.group);
  });
}

// The fields of `options` as options that override values read elsewhere (convert: the
// input file's material): no default shown (it is the input's), and after parsing
// override_given_fields copies the ones given on the command line.
template <class Options>
void add_overriding_fields(CLI::App* sub, Options& options,
                           const std::vector<std::string>& skip = {}) {
  add_fields(sub, options, skip);
  Options::for_each_field(options, [&](const FieldInfo& f, const auto&) {
    if (CLI::Option* opt = sub->get_option_no_throw(f.flag()))
      opt->default_str("")->description(f.meaning + " (default: the input's)");
  });
}

template <class Options>
void override_given_fields(const CLI::App& sub, const Options& given, Options& target) {
  std::vector<const void*> values;  // the fields of `given`, in the list's order
  Options::for_each_field(given, [&](const FieldInfo&, const auto& m) { values.push_back(&m); });
  std::size_t k = 0;
  Options::for_each_field(target, [&](const FieldInfo& f, auto&& member) {
    using T = std::decay_t<decltype(member)>;
    const void* value = values[k++];
    if constexpr (!std::is_same_v<T, ChoiceRef>) {
      const CLI::Option* opt = sub.get_option_no_throw(f.flag());
      if (opt && opt->count() > 0) member = *static_cast<const T*>(value);
    }
  });
}

}  // namespace granpack::cli
