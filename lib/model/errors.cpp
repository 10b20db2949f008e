#include "model/errors.hpp"

#include <cmath>
#include <charconv>
#include <cstdio>
#include <sstream>

namespace granpack {

FileError::FileError(const std::string& file, long line, const std::string& what)
    : InputError(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                 excerpt(what, 400)) {}

namespace {

// Length of the valid UTF-8 sequence of at least two bytes starting at text[k], or 0.
std::size_t utf8_sequence(const std::string& text, std::size_t k) {
  const unsigned char c = static_cast<unsigned char>(text[k]);
  const std::size_t len = c >= 0xc2 && c < 0xe0   ? 2
                          : c >= 0xe0 && c < 0xf0 ? 3
                          : c >= 0xf0 && c < 0xf5 ? 4
                                                  : 0;
  if (len == 0 || k + len > text.size()) return 0;
  for (std::size_t m = 1; m < len; ++m)
    if ((static_cast<unsigned char>(text[k + m]) & 0xc0) != 0x80) return 0;
  return len;
}

std::string escaped(const std::string& text) {
  std::string out;
  for (std::size_t k = 0; k < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[k]);
    if (c >= 0x20 && c < 0x7f) {
      out.push_back(text[k++]);
      continue;
    }
    if (const std::size_t len = c >= 0x80 ? utf8_sequence(text, k) : 0) {
      out.append(text, k, len);
      k += len;
      continue;
    }
    char hex[8];
    std::snprintf(hex, sizeof hex, "\\x%02x", c);
    out += hex;
    ++k;
  }
  return out;
}

}  // namespace

std::string excerpt(const std::string& text, std::size_t max_chars) {
  if (text.size() <= max_chars) return escaped(text);
  const std::size_t head = max_chars * 2 / 3, tail = max_chars - head;
  return escaped(text.substr(0, head)) + "..." + escaped(text.substr(text.size() - tail));
}

void require_range(const std::string& name, double value, double lo, double hi,
                   bool lo_inclusive) {
  const bool ok = std::isfinite(value) && (lo_inclusive ? value >= lo : value > lo) &&
                  value < hi;
  if (ok) return;
  char shortest[32];  // the shortest text that reads back as `value`: 0.7, not 0.69999...
  const auto end = std::to_chars(shortest, shortest + sizeof shortest, value).ptr;
  std::ostringstream msg;
  msg << name << " = " << (std::isnan(value) ? std::string("nan") : std::string(shortest, end))
      << ": must be " << (std::isfinite(value) ? "in " : "a finite number in ")
      << (lo_inclusive ? "[" : "(") << format_number(lo) << ", " << format_number(hi) << ")";
  throw InputError(msg.str());
}

std::string format_number(double value, int significant) {
  if (std::isnan(value)) return "nan";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", significant, value);
  return buf;
}

}  // namespace granpack
