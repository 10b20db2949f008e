#include "keywords.hpp"

#include <cmath>

#include "model/errors.hpp"

namespace granpack::python {

namespace py = pybind11;

Keywords::Keywords(const py::dict& kwargs, std::string function)
    : kwargs_(kwargs), function_(std::move(function)) {}

py::handle Keywords::find(const std::string& name) {
  if (!kwargs_.contains(name)) return py::handle();
  taken_.insert(name);
  return kwargs_[py::str(name)];
}

void Keywords::finish() const {
  for (const auto& item : kwargs_) {
    const std::string name = py::str(item.first).cast<std::string>();
    if (taken_.count(name) == 0)
      throw py::type_error(function_ + "() got an unexpected keyword argument '" + name +
                           "' (granpack.keywords(\"" + function_ + "\") lists them)");
  }
}

// Python's bool is an int: refused for a number, as a number is refused for a flag.
double Keywords::number(const FieldInfo& f, py::handle value, bool whole) const {
  const bool is_bool = py::isinstance<py::bool_>(value) ||
                       py::str(value.get_type().attr("__name__")).cast<std::string>() == "bool_";
  const bool is_number = !is_bool && (PyLong_Check(value.ptr()) || PyFloat_Check(value.ptr()) ||
                                      PyNumber_Check(value.ptr()));
  if (!is_number)
    throw py::type_error(function_ + "(): " + f.name + " takes a " +
                         (whole ? "whole number" : "number") + ", not " +
                         py::str(value.get_type().attr("__name__")).cast<std::string>());
  if (whole && !PyIndex_Check(value.ptr())) {  // 3.0 is not an int keyword
    const double v = value.cast<double>();
    if (std::floor(v) != v || !std::isfinite(v))
      throw py::type_error(function_ + "(): " + f.name + " takes a whole number, not " +
                           shortest_number(v));
    return v;
  }
  return whole ? value.cast<double>() : py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>();
}

void Keywords::check(const FieldInfo& f, double v, bool whole) const {
  FieldRange r = f.range;
  r.integer = r.integer || whole;
  if (r.contains(v)) return;
  throw InputError(function_ + "(): " + f.name + " = " + shortest_number(v) +
                   ". Violated constraint: " + r.describe(f.name) + ".");
}

void Keywords::assign(const FieldInfo& f, double& member, py::handle value) const {
  const double v = number(f, value, false);
  check(f, v, false);
  member = v;
}

void Keywords::assign(const FieldInfo& f, int& member, py::handle value) const {
  const double v = number(f, value, true);
  check(f, v, true);
  member = static_cast<int>(v);
}

void Keywords::assign(const FieldInfo& f, long& member, py::handle value) const {
  const double v = number(f, value, true);
  check(f, v, true);
  member = value.cast<long>();
}

// A seed: any whole number from 0 to 2^64 - 1, exactly.
void Keywords::assign(const FieldInfo& f, std::uint64_t& member, py::handle value) const {
  number(f, value, true);
  try {
    member = py::int_(py::reinterpret_borrow<py::object>(value)).cast<std::uint64_t>();
  } catch (const py::cast_error&) {
    throw InputError(function_ + "(): " + f.name + " = " +
                     py::str(value).cast<std::string>() +
                     ". Violated constraint: 0 <= " + f.name + " < 2^64, a whole number.");
  }
}

// A flag: True sets what --name sets (a negated field's --name sets the member false).
void Keywords::assign(const FieldInfo& f, bool& member, py::handle value) const {
  const bool is_bool = py::isinstance<py::bool_>(value) ||
                       py::str(value.get_type().attr("__name__")).cast<std::string>() == "bool_";
  if (!is_bool)
    throw py::type_error(function_ + "(): " + f.name + " is a flag: True or False, not " +
                         py::str(value.get_type().attr("__name__")).cast<std::string>());
  member = value.cast<bool>() != f.negated;
}

void Keywords::assign(const FieldInfo& f, const ChoiceRef& member, py::handle value) const {
  if (!py::isinstance<py::str>(value))
    throw py::type_error(function_ + "(): " + f.name + " takes a string, not " +
                         py::str(value.get_type().attr("__name__")).cast<std::string>());
  const std::string s = value.cast<std::string>();
  bool known = false;
  std::string names;
  for (const std::string& n : member.names) {
    known = known || n == s;
    names += (names.empty() ? "" : ", ") + n;
  }
  if (!known)
    throw InputError(function_ + "(): " + f.name + " = '" + s + "'. Violated constraint: one of " +
                     names + ".");
  member.set(s);
}

std::string Keywords::value_text(const std::vector<double>& member) {
  if (member.empty()) return "None";
  std::string t;
  for (double v : member) t += (t.empty() ? "(" : ", ") + shortest_number(v);
  return t + ")";
}

void Keywords::assign(const FieldInfo& f, std::vector<double>& member, py::handle value) const {
  if (value.is_none()) {
    member.clear();
    return;
  }
  if (py::isinstance<py::str>(value) || !PySequence_Check(value.ptr()))
    throw py::type_error(function_ + "(): " + f.name + " takes three numbers, not " +
                         py::str(value.get_type().attr("__name__")).cast<std::string>());
  const py::sequence items = py::reinterpret_borrow<py::sequence>(value);
  if (items.size() != 3)
    throw InputError(function_ + "(): " + f.name + " has " + std::to_string(items.size()) +
                     " values. Violated constraint: three numbers (exx, eyy, ezz).");
  std::vector<double> v;
  for (const py::handle x : items) {
    v.push_back(number(f, x, false));
    check(f, v.back(), false);
  }
  member = v;
}

}  // namespace granpack::python
