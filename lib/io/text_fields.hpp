#pragma once
// Small text helpers shared by the state readers and writers in lib/io (not a public API).
//
// Numbers go through std::to_chars / std::from_chars: locale independent, and the shortest
// decimal that reads back to the same double, so every double written here round-trips
// bitwise (including -0, subnormals, inf and nan).
#include <istream>
#include <string>
#include <string_view>
#include <vector>

#include "model/packing.hpp"

namespace granpack::detail {

// Shortest decimal text that parses back to exactly `value` ("0.1", "-0", "7e+10", "inf").
std::string format_double(double value);

// "x y z", each as format_double.
std::string format_vec3(const Vec3& v);

// The token as a number / an integer, or FileError "FILE:LINE: FIELD: 'TOKEN' is not a
// number" ("an integer").
double number_field(std::string_view token, const std::string& field, const std::string& file,
                    long line);
long integer_field(std::string_view token, const std::string& field, const std::string& file,
                   long line);

// True and *value set when the whole token is a decimal floating-point number (an optional
// leading '+' is accepted, as are "inf" and "nan"). Out-of-range tokens ("1e999") fail.
bool parse_double(std::string_view token, double* value);

// True and *value set when the whole token is a decimal integer (optional sign).
bool parse_long(std::string_view token, long* value);

// Whitespace-separated tokens of `text`; the views point into `text`.
std::vector<std::string_view> split_tokens(std::string_view text);

std::string to_lower(std::string_view text);

// Reads a stream line by line and counts lines (1-based). A trailing '\r' (CRLF files) is
// dropped, and a UTF-8 byte order mark before the first line. Bounded work
// (docs/state-format.md, size bounds): a line longer than kMaxLineBytes, or more bytes
// than the file's declared counts allow (allow_rows), throws FileError "NAME:LINE: ..."
// instead of reading on (`analyze /dev/zero` ends at once).
class LineReader {
 public:
  // Longest line of any format: a grain row is ~300 bytes, an extended XYZ comment line
  // with every property under 2 kB.
  static constexpr long kMaxLineBytes = 65536;
  // Bytes allowed per declared row (grain, contact, atom) and for the header before the
  // counts: 4 kB a row is ten times the longest row written, comments included.
  static constexpr long kMaxRowBytes = 4096;
  static constexpr long kMaxHeaderBytes = 1 << 20;

  LineReader(std::istream& in, const std::string& name) : in_(in), name_(name) {}
  // False at end of file (and on a read error: check bad()).
  bool next(std::string* line);
  long line_number() const { return line_number_; }
  bool bad() const { return in_.bad(); }
  // From here on, at most `rows` more declared rows (plus a header's worth of bytes).
  void allow_rows(long rows);

 private:
  std::istream& in_;
  const std::string& name_;
  long line_number_ = 0;
  long bytes_read_ = 0;
  long byte_limit_ = kMaxHeaderBytes;
};

// What every line-based state parser shares: the reader, the file name, and errors and
// numbers reported at the current line ("NAME:LINE: what").
class TextParser {
 protected:
  TextParser(std::istream& in, const std::string& name) : reader_(in, name), name_(name) {}
  [[noreturn]] void fail(const std::string& what) const;
  // The next line into *line; false at the end of the file; "read error" on a failure.
  bool read_line(std::string* line);
  double number(std::string_view token, const std::string& field) const {
    return number_field(token, field, name_, reader_.line_number());
  }
  long integer(std::string_view token, const std::string& field) const {
    return integer_field(token, field, name_, reader_.line_number());
  }

  LineReader reader_;
  const std::string& name_;
};

// Packing::validate(), its InputError rethrown as FileError "NAME: what".
void validate_read_packing(const Packing& packing, const std::string& name);

}  // namespace granpack::detail
