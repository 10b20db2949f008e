#pragma once
// Bad input is reported by exceptions whose message a user can act on (STYLE.md 8):
// the parameter, its value, and the allowed range; file and line for files.
#include <cstddef>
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
// lo < value < hi (lo <= value when lo_inclusive). NaN and +-inf always fail, also for an
// infinite bound ("must be a finite number in ..."); the bounds print with %g.
void require_range(const std::string& name, double value, double lo, double hi,
                   bool lo_inclusive);

// `text` for a message: control bytes and bytes that are not valid UTF-8 as \xNN, and cut
// to about `max_chars` (head...tail) when longer. FileError applies it to its message, so
// that binary garbage read from a file never reaches the terminal raw.
std::string excerpt(const std::string& text, std::size_t max_chars = 80);

// A number for a message: printf's %.<significant>g, NaN as "nan" (never "-nan").
std::string format_number(double value, int significant = 6);

}  // namespace granpack
