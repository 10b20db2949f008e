#include "model/errors.hpp"

#include <cmath>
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
  std::ostringstream msg;
  msg.precision(17);
  msg << name << " = " << value << ": must be in " << (lo_inclusive ? "[" : "(") << lo
      << ", " << hi << ")";
  throw InputError(msg.str());
}

}  // namespace granpack
