#include "model/option_fields.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "model/errors.hpp"

namespace granpack {

namespace {
FieldRange make_range(double lo, double hi, bool lo_closed, bool hi_closed) {
  FieldRange r;
  r.lo = lo;
  r.hi = hi;
  r.lo_closed = lo_closed;
  r.hi_closed = hi_closed;
  return r;
}
}  // namespace

FieldRange open_range(double lo, double hi) { return make_range(lo, hi, false, false); }
FieldRange closed_range(double lo, double hi) { return make_range(lo, hi, true, true); }
FieldRange closed_open_range(double lo, double hi) { return make_range(lo, hi, true, false); }
FieldRange open_closed_range(double lo, double hi) { return make_range(lo, hi, false, true); }
FieldRange above(double lo) { return make_range(lo, INFINITY, false, false); }
FieldRange at_least(double lo) { return make_range(lo, INFINITY, true, false); }
FieldRange zero_or(FieldRange r) {
  r.or_zero = true;
  return r;
}

bool FieldRange::contains(double v) const {
  if (or_zero && v == 0.0) return true;
  // Written so that NaN fails every comparison, hence the range.
  const bool above_lo = lo_closed ? v >= lo : v > lo;
  const bool below_hi = hi_closed ? v <= hi : v < hi;
  return above_lo && below_hi && (!integer || std::floor(v) == v);
}

std::string FieldRange::describe(const std::string& name) const {
  std::ostringstream s;
  if (or_zero) s << name << " = 0 or ";
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo) s << shortest_number(lo) << (lo_closed ? " <= " : " < ");
  s << name;
  if (has_hi) s << (hi_closed ? " <= " : " < ") << shortest_number(hi);
  if (!has_lo && !has_hi) s << " finite";
  if (integer) s << ", a whole number";
  return s.str();
}

std::string FieldInfo::flag() const {
  std::string f = "--" + name;
  for (char& c : f)
    if (c == '_') c = '-';
  return f;
}

std::string FieldInfo::flag_names() const {
  return short_name ? std::string("-") + short_name + "," + flag() : flag();
}

std::string shortest_number(double v) {
  if (std::isnan(v)) return "nan";
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, v).ptr;
  return std::string(text, end);
}

void check_field(const std::string& owner, const FieldInfo& field, double v) {
  if (field.range.contains(v)) return;
  throw InputError(owner + "::" + field.name + " = " + shortest_number(v) +
                   ". Violated constraint: " + field.range.describe(field.name) + ".");
}

}  // namespace granpack
