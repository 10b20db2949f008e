#include "model/errors.hpp"

#include <cmath>
#include <charconv>
#include <cstdio>
#include <sstream>

namespace granpack {

FileError::FileError(const std::string& file, long line, const std::string& what)
    : InputError(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                 what) {}

void require_range(const std::string& name, double value, double lo, double hi,
                   bool lo_inclusive) {
  const bool ok = std::isfinite(value) && (lo_inclusive ? value >= lo : value > lo) &&
                  value < hi;
  if (ok) return;
  char shortest[32];  // the shortest text that reads back as `value`: 0.7, not 0.69999...
  const auto end = std::to_chars(shortest, shortest + sizeof shortest, value).ptr;
  std::ostringstream msg;
  msg << name << " = " << std::string(shortest, end) << ": must be in " << (lo_inclusive ? "[" : "(") << lo
      << ", " << hi << ")";
  throw InputError(msg.str());
}

std::string format_number(double value, int significant) {
  if (std::isnan(value)) return "nan";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", significant, value);
  return buf;
}

}  // namespace granpack
