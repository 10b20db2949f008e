#pragma once
// Python keywords onto Options structs through their field lists (model/option_fields.hpp):
// a keyword is a field's name (the CLI option with '_' for '-': newton_tol is --newton-tol),
// its type the member's, its range the field's. A field added to an Options struct is
// thereby a keyword of every function that takes that struct: nothing here names a field.
// The CLI's programmatic fields (FieldInfo::programmatic) are keywords too. Besides the
// members of model/option_fields.hpp, a std::vector<double> field is a triple of numbers
// (the calls' own lists: relax's strain).
#include <pybind11/pybind11.h>

#include <cstdint>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "model/option_fields.hpp"

namespace granpack::python {

// One keyword as granpack.keywords() lists it.
struct KeywordInfo {
  std::string name, meaning, group, default_text, range;
};

class Keywords {
 public:
  // `kwargs` is read, not changed; `function` names the caller in messages ("relax").
  Keywords(const pybind11::dict& kwargs, std::string function);

  // Takes the keywords named by the fields of `options` (Options::for_each_field), but
  // those in `skip` (fields the function sets itself).
  template <class Options>
  Keywords& fields(Options& options, const std::vector<std::string>& skip = {}) {
    return fields_of<Options>(options, skip);
  }
  // The same with the field list of `List` over `target` (List::for_each_field(target, v)):
  // the CLI's own options that are not fields of an Options struct (keyword_lists.hpp).
  template <class List, class Target>
  Keywords& fields_of(Target& target, const std::vector<std::string>& skip = {}) {
    List::for_each_field(target, [&](const FieldInfo& f, auto&& member) {
      for (const auto& s : skip)
        if (s == f.name) return;
      seen_.push_back({f.name, f.meaning, f.group, value_text(member), range_text(f, member)});
      if (const pybind11::handle value = find(f.name)) assign(f, member, value);
    });
    return *this;
  }

  // Throws TypeError for a keyword no field took, as Python does for an unknown keyword.
  void finish() const;
  const std::vector<KeywordInfo>& seen() const { return seen_; }

 private:
  pybind11::handle find(const std::string& name);
  template <class T>
  static std::string value_text(const T& member) {
    return field_text(member);
  }
  static std::string value_text(const std::vector<double>& member);
  template <class T>
  static std::string range_text(const FieldInfo& f, const T&) {
    if constexpr (std::is_same_v<T, ChoiceRef>) return "";
    else if constexpr (std::is_same_v<T, bool>) return "True or False";
    else if constexpr (std::is_same_v<T, std::vector<double>>)
      return "three numbers, each " + f.range.describe(f.name);
    else {
      FieldRange r = f.range;
      r.integer = r.integer || std::is_integral_v<T>;
      return r.describe(f.name);
    }
  }
  // The value into the member; ValueError (InputError) outside the field's range or for a
  // bad choice, TypeError for a value of the wrong type.
  void assign(const FieldInfo& f, double& member, pybind11::handle value) const;
  void assign(const FieldInfo& f, int& member, pybind11::handle value) const;
  void assign(const FieldInfo& f, long& member, pybind11::handle value) const;
  void assign(const FieldInfo& f, std::uint64_t& member, pybind11::handle value) const;
  void assign(const FieldInfo& f, bool& member, pybind11::handle value) const;
  void assign(const FieldInfo& f, const ChoiceRef& member, pybind11::handle value) const;
  // A triple (relax's strain): None, or a sequence of three numbers in the field's range.
  void assign(const FieldInfo& f, std::vector<double>& member, pybind11::handle value) const;
  double number(const FieldInfo& f, pybind11::handle value, bool whole) const;
  void check(const FieldInfo& f, double v, bool whole) const;

  pybind11::dict kwargs_;
  std::string function_;
  std::set<std::string> taken_;
  std::vector<KeywordInfo> seen_;
};

}  // namespace granpack::python
