#include "io/native_state.hpp"

#include <algorithm>
#include <climits>
#include <stdexcept>
#include <string_view>
#include <unordered_set>
#include <vector>

#include "io/text_fields.hpp"
#include "model/errors.hpp"

namespace granpack {
namespace {

constexpr std::string_view kMagic = "granpack-state";

// Column labels, used in the file's comment lines and in error messages.
constexpr const char* kGrainFields[] = {"index", "radius", "x",  "y",  "z", "vx",
                                        "vy",    "vz",     "wx", "wy", "wz"};
constexpr int kGrainColumns = 11;
constexpr const char* kContactFields[] = {"i", "j", "tx", "ty", "tz", "nx", "ny", "nz", "overlap"};
constexpr int kContactColumns = 9;
constexpr const char* kFineFields[] = {"index", "fx", "fy", "fz"};
constexpr int kFineColumns = 4;

void append_number(std::string* line, double value) {
  line->push_back(' ');
  line->append(detail::format_double(value));
}

void append_vec(std::string* line, const Vec3& v) {
  for (int a = 0; a < 3; ++a) append_number(line, v[a]);
}

void check_sizes(const Packing& p) {
  const std::size_t n = p.radius.size();
  if (!p.position_fine.empty() && p.position_fine.size() != n)
    throw InputError("cannot write state: " + std::to_string(p.position_fine.size()) +
                     " fine positions for " + std::to_string(n) + " grains");
  p.require_equal_sizes("cannot write state: ");
  const ContactStore& c = p.contacts;
  const std::size_t m = c.i.size();
  if (c.j.size() != m || c.tangential_force.size() != m || c.normal.size() != m ||
      c.overlap.size() != m)
    throw InputError("cannot write state: contact store arrays disagree in length");
}

// One record-oriented pass over the file. Every error names the line being read.
class NativeParser {
 public:
  NativeParser(std::istream& in, const std::string& name) : reader_(in, name), name_(name) {}

  Packing parse() {
    Packing p;
    read_version();
    read_header(&p);
    read_grains(&p);
    read_fine(&p);
    read_contacts(&p);
    read_end();
    if (reader_.bad()) throw FileError(name_, 0, "read error");
    detail::validate_read_packing(p, name_);
    return p;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw FileError(name_, reader_.line_number(), what);
  }

  // Advances to the next line that holds tokens once its comment is stripped.
  bool next_tokens() {
    while (reader_.next(&line_)) {
      const std::size_t hash = line_.find('#');
      if (hash != std::string::npos) line_.erase(hash);
      tokens_ = detail::split_tokens(line_);
      if (!tokens_.empty()) return true;
    }
    if (reader_.bad()) throw FileError(name_, reader_.line_number(), "read error");
    tokens_.clear();
    return false;
  }

  std::string token(std::size_t k) const { return std::string(tokens_[k]); }

  double number(std::size_t k, const std::string& field) const {
    double v;
    if (!detail::parse_double(tokens_[k], &v)) fail(field + ": '" + token(k) + "' is not a number");
    return v;
  }

  long integer(std::size_t k, const std::string& field) const {
    long v;
    if (!detail::parse_long(tokens_[k], &v)) fail(field + ": '" + token(k) + "' is not an integer");
    return v;
  }

  bool starts_with_number() const {
    double v;
    return detail::parse_double(tokens_[0], &v);
  }

  void read_version() {
    if (!reader_.next(&line_)) {
      if (reader_.bad()) throw FileError(name_, 0, "read error");
      throw FileError(
          name_, 1,
          "empty file: expected 'granpack-state " + std::to_string(kNativeStateVersion) + "'");
    }
    const std::size_t hash = line_.find('#');
    if (hash != std::string::npos) line_.erase(hash);
    tokens_ = detail::split_tokens(line_);
    if (tokens_.size() != 2 || tokens_[0] != kMagic)
      fail("not a granpack state file: the first line must be 'granpack-state " +
           std::to_string(kNativeStateVersion) + "'");
    long version;
    if (!detail::parse_long(tokens_[1], &version))
      fail("format version '" + token(1) + "' is not an integer");
    if (version != kNativeStateVersion)
      fail("unsupported format version " + std::to_string(version) + " (this build reads " +
           std::to_string(kNativeStateVersion) + ")");
  }

  // Keyword lines up to 'grains N', in any order, each at most once. cell.length is
  // required; the others keep the Cell / Material / Packing defaults when absent.
  void read_header(Packing* p) {
    struct Key {
      const char* name;
      int count;
      double* target;
      bool seen;
    };
    Key keys[] = {
        {"cell.length", 3, p->cell.length.data(), false},
        {"cell.strain_rate", 3, p->cell.strain_rate.data(), false},
        {"cell.length_fine", 3, p->cell.length_fine.data(), false},
        {"material.young", 1, &p->material.young, false},
        {"material.poisson", 1, &p->material.poisson, false},
        {"material.friction", 1, &p->material.friction, false},
        {"material.density", 1, &p->material.density, false},
        {"material.damping", 1, &p->material.damping, false},
        {"pressure", 1, &p->pressure, false},
    };
    while (next_tokens()) {
      const std::string_view word = tokens_[0];
      if (word == "grains") break;
      if (word == "contacts" || word == "end")
        fail("expected 'grains N' before '" + token(0) + "'");
      Key* key = std::find_if(std::begin(keys), std::end(keys),
                              [&](const Key& k) { return word == k.name; });
      if (key == std::end(keys)) fail("unknown keyword '" + token(0) + "'");
      if (key->seen) fail("'" + token(0) + "' is given twice");
      const int found = static_cast<int>(tokens_.size()) - 1;
      if (found != key->count)
        fail("expected " + std::to_string(key->count) + (key->count == 1 ? " number" : " numbers") +
             " after '" + token(0) + "', found " + std::to_string(found));
      for (int a = 0; a < key->count; ++a) key->target[a] = number(a + 1, key->name);
      key->seen = true;
    }
    if (tokens_.empty()) fail("unexpected end of file: expected 'grains N'");
    if (!keys[0].seen) fail("'cell.length' must be given before 'grains'");
  }

  // Reads "WORD COUNT" and returns COUNT, 0 <= COUNT <= INT_MAX.
  long section_count(const char* word) {
    if (tokens_.size() != 2) fail("expected '" + std::string(word) + " COUNT'");
    const long count = integer(1, word);
    if (count < 0 || count > INT_MAX)
      fail(std::string(word) + " count " + std::to_string(count) + " is out of range");
    reader_.allow_rows(count);  // the file's size bound follows from its counts
    return count;
  }

  // True when the current line starts with one of the format's keywords (not a data row).
  bool is_keyword_line() const {
    static constexpr std::string_view kKeywords[] = {
        "grains",           "contacts",         "end",              "fine",
        "cell.length",      "cell.strain_rate", "pressure",         "cell.length_fine",
        "material.young",   "material.poisson", "material.friction",
        "material.density", "material.damping"};
    return std::find(std::begin(kKeywords), std::end(kKeywords), tokens_[0]) != std::end(kKeywords);
  }

  // Advances to data row k of a section of `count` rows named `plural` ("grains", ...):
  // every error names the line, the row and what was expected.
  void next_row(long k, long count, const char* plural, std::size_t columns,
                const std::string& what) {
    if (!next_tokens())
      fail("unexpected end of file: expected " + std::to_string(count) + " " + plural +
           ", found " + std::to_string(k));
    if (is_keyword_line())
      fail("expected " + std::to_string(count) + " " + plural + ", found " + std::to_string(k) +
           " before '" + token(0) + "'");
    if (tokens_.size() != columns)
      fail("expected " + std::to_string(columns) + " numbers for " + what + ", found " +
           std::to_string(tokens_.size()));
  }

  void read_grains(Packing* p) {
    const long n = section_count("grains");
    const std::size_t reserve = static_cast<std::size_t>(std::min(n, 1L << 20));
    p->radius.reserve(reserve);
    p->position.reserve(reserve);
    p->velocity.reserve(reserve);
    p->angular_velocity.reserve(reserve);
    for (long k = 0; k < n; ++k) {
      const std::string what = "grain " + std::to_string(k);
      next_row(k, n, "grains", kGrainColumns, what);
      const long index = integer(0, what + " index");
      if (index != k)
        fail("grains must be listed in order: expected index " + std::to_string(k) + ", found " +
             std::to_string(index));
      double v[kGrainColumns];
      for (int c = 1; c < kGrainColumns; ++c) v[c] = number(c, what + " " + kGrainFields[c]);
      p->radius.push_back(v[1]);
      p->position.emplace_back(v[2], v[3], v[4]);
      p->velocity.emplace_back(v[5], v[6], v[7]);
      p->angular_velocity.emplace_back(v[8], v[9], v[10]);
    }
  }

  // Optional 'fine N' section (N = the number of grains): the sub-ulp parts of the
  // positions written after a Newton refinement. Leaves the next line's tokens read.
  void read_fine(Packing* p) {
    const long n = static_cast<long>(p->radius.size());
    if (!next_tokens()) fail("unexpected end of file: expected 'contacts M'");
    if (tokens_[0] != "fine") return;
    const long count = section_count("fine");
    if (count != n)
      fail("'fine " + std::to_string(count) + "' must list all " + std::to_string(n) + " grains");
    p->position_fine.reserve(static_cast<std::size_t>(n));
    for (long k = 0; k < n; ++k) {
      const std::string what = "fine position " + std::to_string(k);
      next_row(k, n, "fine positions", kFineColumns, what);
      const long index = integer(0, what + " index");
      if (index != k)
        fail("fine positions must be listed in order: expected index " + std::to_string(k) +
             ", found " + std::to_string(index));
      double v[kFineColumns];
      for (int c = 1; c < kFineColumns; ++c) v[c] = number(c, what + " " + kFineFields[c]);
      p->position_fine.emplace_back(v[1], v[2], v[3]);
    }
    fine_read_ = true;
    if (!next_tokens()) fail("unexpected end of file: expected 'contacts M'");
  }

  void read_contacts(Packing* p) {
    const long n = static_cast<long>(p->radius.size());
    if (tokens_[0] != "contacts") {
      if (starts_with_number())
        fail(std::string(fine_read_ ? "more fine-position" : "more grain") + " lines than the " +
             std::to_string(n) + " declared by '" + (fine_read_ ? "fine " : "grains ") +
             std::to_string(n) + "'");
      fail("expected 'contacts M', found '" + token(0) + "'");
    }
    const long m = section_count("contacts");
    contacts_declared_ = m;
    std::unordered_set<std::uint64_t> seen;
    ContactStore& store = p->contacts;
    for (long c = 0; c < m; ++c) {
      const std::string what = "contact " + std::to_string(c);
      next_row(c, m, "contacts", kContactColumns, what);
      const long a = integer(0, what + " i");
      const long b = integer(1, what + " j");
      if (a < 0 || b >= n || a >= b)
        fail(what + ": grains (" + std::to_string(a) + ", " + std::to_string(b) +
             ") must satisfy 0 <= i < j < " + std::to_string(n));
      if (!seen.insert(ContactStore::key(static_cast<int>(a), static_cast<int>(b))).second)
        fail(what + ": pair (" + std::to_string(a) + ", " + std::to_string(b) +
             ") is listed twice");
      double v[kContactColumns];
      for (int k = 2; k < kContactColumns; ++k) v[k] = number(k, what + " " + kContactFields[k]);
      store.push_back(static_cast<int>(a), static_cast<int>(b), Vec3(v[2], v[3], v[4]),
                      Vec3(v[5], v[6], v[7]), v[8]);
    }
  }

  void read_end() {
    if (!next_tokens()) fail("unexpected end of file: expected 'end'");
    if (tokens_[0] != "end" || tokens_.size() != 1) {
      if (starts_with_number())
        fail("more contact lines than the " + std::to_string(contacts_declared_) +
             " declared by 'contacts " + std::to_string(contacts_declared_) + "'");
      fail("expected 'end', found '" + token(0) + "'");
    }
    if (next_tokens()) fail("unexpected content after 'end'");
  }

  detail::LineReader reader_;
  const std::string& name_;
  std::string line_;
  std::vector<std::string_view> tokens_;
  long contacts_declared_ = 0;
  bool fine_read_ = false;
};

}  // namespace

void write_native_state(const Packing& p, std::ostream& out) {
  check_sizes(p);
  std::string line;
  auto emit = [&](const char* key, const double* v, int count) {
    line = key;
    for (int a = 0; a < count; ++a) append_number(&line, v[a]);
    line.push_back('\n');
    out << line;
  };
  out << kMagic << ' ' << kNativeStateVersion << '\n';
  out << "# granpack native state; SI units (m, s, kg, Pa, rad); see docs/state-format.md\n";
  emit("cell.length", p.cell.length.data(), 3);
  emit("cell.strain_rate", p.cell.strain_rate.data(), 3);
  if (!p.cell.length_fine.isZero(0.0)) emit("cell.length_fine", p.cell.length_fine.data(), 3);
  emit("material.young", &p.material.young, 1);
  emit("material.poisson", &p.material.poisson, 1);
  emit("material.friction", &p.material.friction, 1);
  emit("material.density", &p.material.density, 1);
  emit("material.damping", &p.material.damping, 1);
  emit("pressure", &p.pressure, 1);

  out << "grains " << p.radius.size() << "\n#";
  for (const char* f : kGrainFields) out << ' ' << f;
  out << '\n';
  for (std::size_t k = 0; k < p.radius.size(); ++k) {
    line = std::to_string(k);
    append_number(&line, p.radius[k]);
    append_vec(&line, p.position[k]);
    append_vec(&line, p.velocity[k]);
    append_vec(&line, p.angular_velocity[k]);
    line.push_back('\n');
    out << line;
  }

  if (p.has_fine_positions()) {
    out << "fine " << p.position_fine.size() << "\n#";
    for (const char* f : kFineFields) out << ' ' << f;
    out << '\n';
    for (std::size_t k = 0; k < p.position_fine.size(); ++k) {
      line = std::to_string(k);
      append_vec(&line, p.position_fine[k]);
      line.push_back('\n');
      out << line;
    }
  }

  const ContactStore& c = p.contacts;
  out << "contacts " << c.size() << "\n#";
  for (const char* f : kContactFields) out << ' ' << f;
  out << '\n';
  for (std::size_t k = 0; k < c.size(); ++k) {
    line = std::to_string(c.i[k]) + ' ' + std::to_string(c.j[k]);
    append_vec(&line, c.tangential_force[k]);
    append_vec(&line, c.normal[k]);
    append_number(&line, c.overlap[k]);
    line.push_back('\n');
    out << line;
  }
  out << "end\n";
}

Packing read_native_state(std::istream& in, const std::string& name) {
  return NativeParser(in, name).parse();
}

}  // namespace granpack
