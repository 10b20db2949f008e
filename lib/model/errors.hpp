#pragma once
// Bad input is reported by exceptions whose message a user can act on (STYLE.md 8):
// the parameter, its value, and the allowed range; file and line for files.
#include <stdexcept>
#include <string>

namespace granpack {

class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// An error in a file: "FILE:LINE: what".
class FileError : public InputError {
 public:
  FileError(const std::string& file, long line, const std::string& what);
};

// Throws InputError "NAME = VALUE: must be in (lo, hi)" ("[" when inclusive) unless
// lo < value < hi (lo <= value when lo_inclusive). NaN always fails.
void require_range(const std::string& name, double value, double lo, double hi,
                   bool lo_inclusive);

// A number for a message: printf's %.<significant>g, NaN as "nan" (never "-nan").
std::string format_number(double value, int significant = 6);

}  // namespace granpack
