#include "io/text_fields.hpp"

#include "model/errors.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <climits>
#include <cstdio>
#include <system_error>

namespace granpack::detail {
namespace {

// Drops one leading '+' (from_chars takes only '-'); false when nothing numeric can follow.
bool strip_plus(std::string_view* token) {
  if (!token->empty() && token->front() == '+') {
    token->remove_prefix(1);
    if (!token->empty() && (token->front() == '-' || token->front() == '+')) return false;
  }
  return !token->empty();
}

}  // namespace

std::string format_double(double value) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), value);
  return std::string(buf, res.ptr);
}

std::string format_vec3(const Vec3& v) {
  return format_double(v[0]) + ' ' + format_double(v[1]) + ' ' + format_double(v[2]);
}

double number_field(std::string_view token, const std::string& field, const std::string& file,
                    long line) {
  double v;
  if (!parse_double(token, &v))
    throw FileError(file, line, field + ": '" + std::string(token) + "' is not a number");
  return v;
}

long integer_field(std::string_view token, const std::string& field, const std::string& file,
                   long line) {
  long v;
  if (!parse_long(token, &v))
    throw FileError(file, line, field + ": '" + std::string(token) + "' is not an integer");
  return v;
}

void TextParser::fail(const std::string& what) const {
  throw FileError(name_, reader_.line_number(), what);
}

bool TextParser::read_line(std::string* line) {
  if (reader_.next(line)) return true;
  if (reader_.bad()) fail("read error");
  return false;
}

bool parse_double(std::string_view token, double* value) {
  if (!strip_plus(&token)) return false;
  const char* end = token.data() + token.size();
  const auto res = std::from_chars(token.data(), end, *value, std::chars_format::general);
  return res.ec == std::errc() && res.ptr == end;
}

bool parse_long(std::string_view token, long* value) {
  if (!strip_plus(&token)) return false;
  const char* end = token.data() + token.size();
  const auto res = std::from_chars(token.data(), end, *value);
  return res.ec == std::errc() && res.ptr == end;
}

std::vector<std::string_view> split_tokens(std::string_view text) {
  std::vector<std::string_view> tokens;
  std::size_t k = 0;
  while (k < text.size()) {
    while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
    const std::size_t start = k;
    while (k < text.size() && !std::isspace(static_cast<unsigned char>(text[k]))) ++k;
    if (k > start) tokens.push_back(text.substr(start, k - start));
  }
  return tokens;
}

std::string to_lower(std::string_view text) {
  std::string s(text);
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool LineReader::next(std::string* line) {
  line->clear();
  const long start_line = line_number_ + 1;
  std::streambuf* buf = in_.rdbuf();
  for (;;) {
    const int c = buf->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      if (line->empty()) {
        in_.setstate(std::ios::eofbit);
        return false;
      }
      break;
    }
    if (++bytes_read_ > byte_limit_)
      throw FileError(name_, start_line,
                      "the file goes on past " + std::to_string(byte_limit_) +
                          " bytes, more than its declared counts allow (" +
                          std::to_string(kMaxRowBytes) + " bytes a row)");
    if (c == '\n') break;
    if (static_cast<long>(line->size()) >= kMaxLineBytes)
      throw FileError(name_, start_line,
                      "line longer than " + std::to_string(kMaxLineBytes) + " bytes (" +
                          excerpt(*line, 40) + "): not a state file");
    line->push_back(static_cast<char>(c));
  }
  line_number_ = start_line;
  if (line_number_ == 1 && line->compare(0, 3, "\xEF\xBB\xBF") == 0) line->erase(0, 3);
  if (!line->empty() && line->back() == '\r') line->pop_back();
  return true;
}

void LineReader::allow_rows(long rows) {
  const long room = std::max(0L, rows) < (LONG_MAX - 2 * kMaxHeaderBytes) / kMaxRowBytes
                        ? rows * kMaxRowBytes + kMaxHeaderBytes
                        : LONG_MAX / 2;
  byte_limit_ = bytes_read_ + room;
}


void validate_read_packing(const Packing& packing, const std::string& name) {
  try {
    packing.validate();
  } catch (const std::invalid_argument& e) {
    throw FileError(name, 0, e.what());
  }
}

}  // namespace granpack::detail
