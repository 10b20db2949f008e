#include "io/xyz_state.hpp"

#include <algorithm>
#include <cctype>
#include <climits>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "io/text_fields.hpp"
#include "model/errors.hpp"

namespace granpack {
namespace {

using detail::format_double;

bool any_nonzero(const std::vector<Vec3>& v) {
  return std::any_of(v.begin(), v.end(), [](const Vec3& x) { return !(x.array() == 0.0).all(); });
}

struct KeyValue {
  std::string key;  // lower case
  std::string value;
};

// One column group of Properties=name:type:count.
struct Column {
  std::string name;  // lower case
  char type;         // S, R, I or L
  int count;
  int offset;  // first field of the group on an atom line
};

class XyzParser : detail::TextParser {
 public:
  XyzParser(std::istream& in, const std::string& name) : TextParser(in, name) {}

  Packing parse() {
    Packing p;
    const long n = read_count();
    read_comment_line(&p);
    read_grains(n, &p);
    detail::validate_read_packing(p, name_);
    return p;
  }

 private:
  bool next_line() { return read_line(&line_); }

  Vec3 vec3(const std::string& value, const std::string& field) const {
    const auto tokens = detail::split_tokens(value);
    if (tokens.size() != 3)
      fail(field + ": expected 3 numbers, found " + std::to_string(tokens.size()));
    return Vec3(number(tokens[0], field), number(tokens[1], field), number(tokens[2], field));
  }

  long read_count() {
    if (!next_line()) throw FileError(name_, 1, "empty file: expected the number of grains");
    const auto tokens = detail::split_tokens(line_);
    long n;
    if (tokens.size() != 1 || !detail::parse_long(tokens[0], &n))
      fail("the first line must hold the number of grains, found '" + line_ + "'");
    if (n < 0 || n > INT_MAX) fail("number of grains " + std::to_string(n) + " is out of range");
    reader_.allow_rows(n + 1);  // the file's size bound follows from its count
    return n;
  }

  // key=value, key="quoted value" (with \" and \\ escapes) or a bare key (a flag, "T").
  std::vector<KeyValue> split_key_values(std::string_view s) const {
    std::vector<KeyValue> out;
    std::size_t k = 0;
    auto skip_space = [&] {
      while (k < s.size() && std::isspace(static_cast<unsigned char>(s[k]))) ++k;
    };
    for (skip_space(); k < s.size(); skip_space()) {
      const std::size_t start = k;
      while (k < s.size() && s[k] != '=' && !std::isspace(static_cast<unsigned char>(s[k]))) ++k;
      KeyValue kv{detail::to_lower(s.substr(start, k - start)), "T"};
      if (kv.key.empty()) fail("'=' without a key");
      skip_space();
      if (k < s.size() && s[k] == '=') {
        ++k;
        skip_space();
        kv.value.clear();
        if (k < s.size() && s[k] == '"') {
          ++k;
          while (k < s.size() && s[k] != '"') {
            if (s[k] == '\\' && k + 1 < s.size()) ++k;
            kv.value.push_back(s[k++]);
          }
          if (k == s.size()) fail("unterminated quoted value for key '" + kv.key + "'");
          ++k;
        } else {
          while (k < s.size() && !std::isspace(static_cast<unsigned char>(s[k])))
            kv.value.push_back(s[k++]);
        }
      }
      for (const KeyValue& prev : out)
        if (prev.key == kv.key) fail("key '" + kv.key + "' is given twice");
      out.push_back(std::move(kv));
    }
    return out;
  }

  void parse_properties(const std::string& value) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    for (;;) {
      const std::size_t colon = value.find(':', start);
      parts.push_back(value.substr(start, colon - start));
      if (colon == std::string::npos) break;
      start = colon + 1;
    }
    if (parts.size() % 3 != 0) fail("Properties='" + value + "': expected name:type:count groups");
    int offset = 0;
    for (std::size_t g = 0; g < parts.size(); g += 3) {
      Column col;
      col.name = detail::to_lower(parts[g]);
      const std::string type = detail::to_lower(parts[g + 1]);
      long count;
      if (col.name.empty() || type.size() != 1 ||
          std::string("sril").find(type[0]) == std::string::npos ||
          !detail::parse_long(parts[g + 2], &count) || count < 1 || count > 1000)
        fail("Properties: malformed column group '" + parts[g] + ":" + parts[g + 1] + ":" +
             parts[g + 2] + "' (expected name:S|R|I|L:count)");
      for (const Column& c : columns_)
        if (c.name == col.name) fail("Properties: column '" + parts[g] + "' is given twice");
      col.type = static_cast<char>(std::toupper(static_cast<unsigned char>(type[0])));
      col.count = static_cast<int>(count);
      col.offset = offset;
      offset += col.count;
      columns_.push_back(col);
    }
    properties_ = value;
    fields_ = offset;
  }

  // The column group `name` (lower case), checked to be real with `count` fields; nullptr
  // when absent and not required.
  const Column* column(const char* name, int count, bool required) const {
    for (const Column& c : columns_) {
      if (c.name != name) continue;
      if (c.type != 'R' || c.count != count)
        fail("Properties: column '" + c.name + "' must be " + name + ":R:" + std::to_string(count) +
             ", found " + c.name + ":" + c.type + ":" + std::to_string(c.count));
      return &c;
    }
    if (required)
      fail("Properties lacks '" + std::string(name) + ":R:" + std::to_string(count) +
           "' (granpack needs pos:R:3 and radius:R:1)");
    return nullptr;
  }

  void read_comment_line(Packing* p) {
    if (!next_line()) fail("unexpected end of file: expected the Lattice/Properties line");
    bool have_lattice = false, have_properties = false;
    for (const KeyValue& kv : split_key_values(line_)) {
      const std::string& key = kv.key;
      if (key == "lattice") {
        const auto t = detail::split_tokens(kv.value);
        if (t.size() != 9) fail("Lattice: expected 9 numbers, found " + std::to_string(t.size()));
        double m[9];
        for (int k = 0; k < 9; ++k) m[k] = number(t[k], "Lattice");
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c)
            if (r != c && m[3 * r + c] != 0.0)
              fail("Lattice: entry " + std::to_string(c + 1) + " of vector " +
                   std::to_string(r + 1) + " is " + std::string(t[3 * r + c]) +
                   "; granpack supports rectangular cells only (off-diagonal entries must "
                   "be 0)");
        p->cell.length = Vec3(m[0], m[4], m[8]);
        have_lattice = true;
      } else if (key == "properties") {
        parse_properties(kv.value);
        have_properties = true;
      } else if (key == "origin") {
        origin_ = vec3(kv.value, "Origin");
      } else if (key == "pbc") {
        const auto t = detail::split_tokens(kv.value);
        if (t.size() != 3) fail("pbc: expected 3 flags, found " + std::to_string(t.size()));
        for (std::string_view f : t) {
          const std::string v = detail::to_lower(f);
          if (v == "f" || v == "false" || v == "0")
            fail("pbc=\"" + kv.value + "\": granpack cells are periodic in all three directions");
          if (v != "t" && v != "true" && v != "1")
            fail("pbc: '" + std::string(f) + "' is not T or F");
        }
      } else if (key == "strain_rate") {
        p->cell.strain_rate = vec3(kv.value, "strain_rate");
      } else if (key == "pressure") {
        p->pressure = number(kv.value, "pressure");
      } else if (key == "young") {
        p->material.young = number(kv.value, "young");
      } else if (key == "poisson") {
        p->material.poisson = number(kv.value, "poisson");
      } else if (key == "friction") {
        p->material.friction = number(kv.value, "friction");
      } else if (key == "density") {
        p->material.density = number(kv.value, "density");
      } else if (key == "damping") {
        p->material.damping = number(kv.value, "damping");
      }
    }
    if (!have_lattice) fail("missing Lattice=\"...\" (a periodic cell is required)");
    if (!have_properties) parse_properties("species:S:1:pos:R:3");  // the extxyz default
    pos_ = column("pos", 3, true);
    radius_ = column("radius", 1, true);
    velo_ = column("velo", 3, false);
    omega_ = column("omega", 3, false);
  }

  Vec3 vec_field(const std::vector<std::string_view>& t, const Column& c,
                 const std::string& what) const {
    const std::string field = what + " " + c.name;
    return Vec3(number(t[c.offset], field), number(t[c.offset + 1], field),
                number(t[c.offset + 2], field));
  }

  void read_grains(long n, Packing* p) {
    p->resize(0);
    const std::size_t reserve = static_cast<std::size_t>(std::min(n, 1L << 20));
    p->radius.reserve(reserve);
    p->position.reserve(reserve);
    for (long k = 0; k < n; ++k) {
      const std::string what = "grain " + std::to_string(k);
      if (!next_line())
        fail("unexpected end of file: expected " + std::to_string(n) + " grains, found " +
             std::to_string(k));
      const auto t = detail::split_tokens(line_);
      if (static_cast<int>(t.size()) != fields_)
        fail("expected " + std::to_string(fields_) + " fields for " + what +
             " (Properties=" + properties_ + "), found " + std::to_string(t.size()));
      const Vec3 x = vec_field(t, *pos_, what) - origin_;
      Vec3 folded = p->cell.wrap(x);
      for (int a = 0; a < 3; ++a)  // in-range coordinates are kept bit for bit
        if (x[a] >= 0.0 && x[a] < p->cell.length[a]) folded[a] = x[a];
      p->position.push_back(folded);
      p->radius.push_back(number(t[radius_->offset], what + " radius"));
      p->velocity.push_back(velo_ ? vec_field(t, *velo_, what) : Vec3::Zero());
      p->angular_velocity.push_back(omega_ ? vec_field(t, *omega_, what) : Vec3::Zero());
    }
    while (next_line())
      if (!detail::split_tokens(line_).empty())
        fail("unexpected content after the " + std::to_string(n) +
             " grains (multi-frame files are not supported)");
  }

  std::string line_;
  std::vector<Column> columns_;
  std::string properties_;
  int fields_ = 0;
  const Column* pos_ = nullptr;
  const Column* radius_ = nullptr;
  const Column* velo_ = nullptr;
  const Column* omega_ = nullptr;
  Vec3 origin_ = Vec3::Zero();
};

}  // namespace

void write_xyz_state(const Packing& p, std::ostream& out) {
  const std::size_t n = p.radius.size();
  p.require_equal_sizes("cannot write XYZ: ");
  const bool velo = any_nonzero(p.velocity);
  const bool omega = any_nonzero(p.angular_velocity);
  const Vec3& L = p.cell.length;
  std::string line = std::to_string(n) + "\nLattice=\"" + format_double(L[0]) + " 0 0 0 " +
                     format_double(L[1]) + " 0 0 0 " + format_double(L[2]) +
                     "\" Properties=species:S:1:pos:R:3:radius:R:1";
  if (velo) line += ":velo:R:3";
  if (omega) line += ":omega:R:3";
  line += " pbc=\"T T T\" strain_rate=\"" + detail::format_vec3(p.cell.strain_rate) + "\"";
  line += " pressure=" + format_double(p.pressure);
  line += " young=" + format_double(p.material.young);
  line += " poisson=" + format_double(p.material.poisson);
  line += " friction=" + format_double(p.material.friction);
  line += " density=" + format_double(p.material.density);
  line += " damping=" + format_double(p.material.damping);
  line += '\n';
  out << line;
  for (std::size_t k = 0; k < n; ++k) {
    line = "G " + detail::format_vec3(p.position[k]) + ' ' + format_double(p.radius[k]);
    if (velo) line += ' ' + detail::format_vec3(p.velocity[k]);
    if (omega) line += ' ' + detail::format_vec3(p.angular_velocity[k]);
    line += '\n';
    out << line;
  }
}

Packing read_xyz_state(std::istream& in, const std::string& name) {
  return XyzParser(in, name).parse();
}

}  // namespace granpack
