#include "io/lammps_dump.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <string_view>
#include <vector>

#include "io/lammps_atoms.hpp"
#include "io/text_fields.hpp"
#include "model/errors.hpp"

namespace granpack {
namespace {

using detail::format_double;

// Column indices of an ATOMS line (-1: absent).
struct Columns {
  int id = -1, x[3] = {-1, -1, -1}, radius = -1, diameter = -1, mass = -1;
  int v[3] = {-1, -1, -1}, w[3] = {-1, -1, -1};
  bool scaled = false;
  int count = 0;
};

class DumpParser : detail::TextParser {
 public:
  DumpParser(std::istream& in, const std::string& name) : TextParser(in, name) {}

  Packing parse() {
    bool any_frame = false;
    while (next_item()) {
      // dump_modify units yes / time yes put UNITS and TIME before a frame's TIMESTEP.
      if (read_units_or_time()) continue;
      if (item_ != "TIMESTEP") fail("expected 'ITEM: TIMESTEP' to start a frame, found 'ITEM: " + item_ + "'");
      read_frame();
      any_frame = true;
    }
    if (!any_frame) throw FileError(name_, 1, "empty file: expected 'ITEM: TIMESTEP'");
    Packing p;
    p.cell.length = length_;
    detail::fill_grains_from_lammps(atoms_, origin_, name_, &p);
    detail::validate_read_packing(p, name_);
    return p;
  }

 private:
  bool next_line() {
    if (!read_line(&line_)) return false;
    tokens_ = detail::split_tokens(line_);
    return true;
  }

  // The next "ITEM: NAME rest" line (blank lines skipped): item_ = NAME's words before any
  // column list, rest_ = the tokens after "ITEM:"; false at the end of the file.
  bool next_item() {
    while (next_line()) {
      if (tokens_.empty()) continue;
      if (tokens_[0] != "ITEM:") fail("expected an 'ITEM:' line, found '" + line_ + "'");
      rest_.assign(tokens_.begin() + 1, tokens_.end());
      item_.clear();
      for (std::string_view t : rest_) {
        if (!item_.empty()) item_ += ' ';
        item_ += t;
      }
      return true;
    }
    return false;
  }

  void expect_line(const std::string& what) {
    if (!next_line()) fail("unexpected end of file: expected " + what);
  }

  // ITEM: UNITS (must be si) or ITEM: TIME (skipped) with its value line; false for
  // another item.
  bool read_units_or_time() {
    if (item_ == "TIME") {
      expect_line("the time");
      return true;
    }
    if (item_ != "UNITS") return false;
    expect_line("the unit style");
    if (tokens_.size() != 1 || tokens_[0] != "si")
      fail("units '" + line_ + "': granpack reads dumps in LAMMPS units si (m, kg, s)");
    return true;
  }

  void read_frame() {
    expect_line("the timestep");
    if (tokens_.size() != 1) fail("expected one timestep number, found '" + line_ + "'");
    integer(tokens_[0], "timestep");
    long count = -1;
    bool box = false;
    while (next_item()) {
      if (read_units_or_time()) {
      } else if (item_ == "NUMBER OF ATOMS") {
        if (count >= 0) fail("'ITEM: NUMBER OF ATOMS' is given twice in the frame");
        expect_line("the number of atoms");
        if (tokens_.size() != 1) fail("expected the number of atoms, found '" + line_ + "'");
        count = integer(tokens_[0], "number of atoms");
        if (count < 0 || count > INT_MAX) fail("number of atoms " + std::to_string(count) + " is out of range");
        reader_.allow_rows(count);  // this frame's size bound follows from its count
      } else if (item_.rfind("BOX BOUNDS", 0) == 0) {
        if (box) fail("'ITEM: BOX BOUNDS' is given twice in the frame");
        read_box();
        box = true;
      } else if (item_.rfind("ATOMS", 0) == 0) {
        if (count < 0) fail("'ITEM: ATOMS' before 'ITEM: NUMBER OF ATOMS'");
        if (!box) fail("'ITEM: ATOMS' before 'ITEM: BOX BOUNDS'");
        read_atoms(count);
        return;
      } else {
        fail("unknown item 'ITEM: " + item_ + "'");
      }
    }
    fail("unexpected end of file: the frame has no 'ITEM: ATOMS'");
  }

  void read_box() {
    const std::vector<std::string_view> words(rest_.begin() + 2, rest_.end());
    for (std::string_view w : words) {
      if (w == "xy" || w == "xz" || w == "yz")
        fail("tilted box ('ITEM: " + item_ + "'): granpack supports rectangular cells only");
      if (w != "pp")
        fail("boundary '" + std::string(w) + "' in 'ITEM: " + item_ +
             "': granpack cells are periodic in all three directions (pp pp pp)");
    }
    if (!words.empty() && words.size() != 3) fail("expected three boundary flags in 'ITEM: " + item_ + "'");
    static const char* const axis[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      expect_line(std::string("the box bounds along ") + axis[a]);
      if (tokens_.size() != 2) fail(std::string("box bounds along ") + axis[a] + ": expected 'lo hi', found '" + line_ + "'");
      const double lo = number(tokens_[0], "box lo"), hi = number(tokens_[1], "box hi");
      if (!(hi > lo)) fail(std::string("box bounds along ") + axis[a] + ": must have hi > lo");
      origin_[a] = lo;
      length_[a] = hi - lo;
    }
  }

  Columns read_columns() const {
    Columns c;
    c.count = static_cast<int>(rest_.size()) - 1;
    static const char* const plain[3] = {"x", "y", "z"}, *unwrapped[3] = {"xu", "yu", "zu"},
                             *scaled[3] = {"xs", "ys", "zs"}, *scaled_u[3] = {"xsu", "ysu", "zsu"},
                             *vel[3] = {"vx", "vy", "vz"}, *omega[3] = {"omegax", "omegay", "omegaz"};
    int found[4][3] = {{-1, -1, -1}, {-1, -1, -1}, {-1, -1, -1}, {-1, -1, -1}};
    for (int k = 0; k < c.count; ++k) {
      const std::string_view n = rest_[k + 1];
      for (int m = 0; m < k; ++m)
        if (rest_[m + 1] == n) fail("'ITEM: ATOMS': column '" + std::string(n) + "' is given twice");
      if (n == "id") c.id = k;
      if (n == "radius") c.radius = k;
      if (n == "diameter") c.diameter = k;
      if (n == "mass") c.mass = k;
      for (int a = 0; a < 3; ++a) {
        if (n == plain[a]) found[0][a] = k;
        if (n == unwrapped[a]) found[1][a] = k;
        if (n == scaled[a]) found[2][a] = k;
        if (n == scaled_u[a]) found[3][a] = k;
        if (n == vel[a]) c.v[a] = k;
        if (n == omega[a]) c.w[a] = k;
      }
    }
    if (c.id < 0) fail("'ITEM: ATOMS' lacks the 'id' column");
    if (c.radius < 0 && c.diameter < 0)
      fail("'ITEM: ATOMS' lacks 'radius' (or 'diameter'): add radius to the dump custom line");
    int style = -1;
    for (int s = 0; s < 4 && style < 0; ++s)
      if (found[s][0] >= 0 && found[s][1] >= 0 && found[s][2] >= 0) style = s;
    if (style < 0) fail("'ITEM: ATOMS' lacks positions: x y z, xu yu zu, xs ys zs or xsu ysu zsu");
    for (int a = 0; a < 3; ++a) c.x[a] = found[style][a];
    c.scaled = style >= 2;
    for (const int* g : {c.v, c.w})
      if ((g[0] >= 0) != (g[1] >= 0) || (g[1] >= 0) != (g[2] >= 0))
        fail("'ITEM: ATOMS' has some but not all of vx vy vz or omegax omegay omegaz");
    return c;
  }

  void read_atoms(long count) {
    const Columns c = read_columns();
    atoms_.clear();
    atoms_.reserve(static_cast<std::size_t>(std::min(count, 1L << 20)));
    for (long k = 0; k < count; ++k) {
      if (!next_line())
        fail("unexpected end of file: expected " + std::to_string(count) + " atoms, found " +
             std::to_string(k));
      if (static_cast<int>(tokens_.size()) != c.count)
        fail("expected " + std::to_string(c.count) + " fields (as the 'ITEM: ATOMS' line), found " +
             std::to_string(tokens_.size()));
      detail::LammpsAtom a;
      a.line = reader_.line_number();
      a.id = integer(tokens_[c.id], "atom id");
      const std::string what = "atom id " + std::to_string(a.id);
      a.radius = c.radius >= 0 ? number(tokens_[c.radius], what + " radius")
                               : 0.5 * number(tokens_[c.diameter], what + " diameter");
      if (!(a.radius > 0.0)) fail(what + ": granpack needs finite spheres (radius > 0)");
      for (int d = 0; d < 3; ++d) {
        const double x = number(tokens_[c.x[d]], what + " position");
        a.position[d] = c.scaled ? origin_[d] + x * length_[d] : x;
      }
      if (c.mass >= 0) {
        const double m = number(tokens_[c.mass], what + " mass");
        if (!(m > 0.0)) fail(what + ": mass must be > 0");
        a.density = m / ((4.0 / 3.0) * M_PI * a.radius * a.radius * a.radius);
      }
      if (c.v[0] >= 0)
        for (int d = 0; d < 3; ++d) a.velocity[d] = number(tokens_[c.v[d]], what + " velocity");
      if (c.w[0] >= 0)
        for (int d = 0; d < 3; ++d)
          a.angular_velocity[d] = number(tokens_[c.w[d]], what + " angular velocity");
      atoms_.push_back(a);
    }
  }

  std::string line_, item_;
  std::vector<std::string_view> tokens_, rest_;
  std::vector<detail::LammpsAtom> atoms_;
  Vec3 origin_ = Vec3::Zero(), length_ = Vec3::Zero();
};

}  // namespace

void write_lammps_dump(const Packing& p, std::ostream& out) {
  const std::size_t n = p.radius.size();
  p.require_equal_sizes("cannot write a LAMMPS dump: ");
  const Vec3& L = p.cell.length;
  out << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n" << n << "\nITEM: BOX BOUNDS pp pp pp\n0 "
      << format_double(L[0]) << "\n0 " << format_double(L[1]) << "\n0 " << format_double(L[2])
      << "\nITEM: ATOMS id type x y z radius mass vx vy vz omegax omegay omegaz\n";
  for (std::size_t k = 0; k < n; ++k) {
    const int g = static_cast<int>(k);
    out << (k + 1) << " 1 " << detail::format_vec3(p.position[k]) << ' ' << format_double(p.radius[k]) << ' '
        << format_double(p.mass(g)) << ' ' << detail::format_vec3(detail::lab_velocity(p, g)) << ' '
        << detail::format_vec3(p.angular_velocity[k]) << '\n';
  }
}

Packing read_lammps_dump(std::istream& in, const std::string& name) {
  return DumpParser(in, name).parse();
}

}  // namespace granpack
