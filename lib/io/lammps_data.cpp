#include "io/lammps_data.hpp"

#include <algorithm>
#include <cctype>
#include <climits>
#include <string_view>
#include <vector>

#include "io/lammps_atoms.hpp"
#include "io/text_fields.hpp"
#include "model/errors.hpp"

namespace granpack {
namespace {

using detail::format_double;

// The LAMMPS unit style a title names ("... units = real"), lower case; "" if none.
std::string title_units(const std::string& title) {
  const std::string t = detail::to_lower(title);
  const std::size_t at = t.find("units");
  if (at == std::string::npos) return "";
  std::size_t k = at + 5;
  while (k < t.size() && (t[k] == ' ' || t[k] == '=' || t[k] == ':')) ++k;
  std::string word;
  while (k < t.size() && (std::isalnum(static_cast<unsigned char>(t[k])) || t[k] == '_'))
    word.push_back(t[k++]);
  return word;
}

class DataParser : detail::TextParser {
 public:
  DataParser(std::istream& in, const std::string& name) : TextParser(in, name) {}

  Packing parse() {
    Packing p;
    read_title(&p);
    std::string section = read_header(&p);
    std::vector<detail::LammpsAtom> atoms;
    bool have_atoms = false, have_velocities = false;
    while (!section.empty()) {
      if (section == "Atoms") {
        if (have_atoms) fail("section 'Atoms' is given twice");
        read_atoms(&atoms);
        have_atoms = true;
      } else if (section == "Velocities") {
        if (!have_atoms) fail("section 'Velocities' before 'Atoms'");
        if (have_velocities) fail("section 'Velocities' is given twice");
        read_velocities(&atoms);
        have_velocities = true;
      } else if (section == "Masses" || section == "Pair Coeffs") {
        skip_entries(section, atom_types_);  // the law and the density are granpack's
      } else if (section == "PairIJ Coeffs") {
        skip_entries(section, atom_types_ * (atom_types_ + 1) / 2);
      } else {
        fail("section '" + section +
             "' is not supported (granpack reads sphere packings: Atoms, Velocities, Masses, "
             "Pair Coeffs)");
      }
      section = next_section();
    }
    if (!have_atoms) fail("no 'Atoms' section (expected " + std::to_string(atom_count_) + " atoms)");
    detail::fill_grains_from_lammps(atoms, origin_, name_, &p);
    detail::validate_read_packing(p, name_);
    return p;
  }

 private:
  // The next line with its comment ('#' onwards) cut off into comment_; false at the end.
  bool next_line() {
    if (!read_line(&line_)) return false;
    const std::size_t hash = line_.find('#');
    comment_ = hash == std::string::npos ? std::string() : line_.substr(hash + 1);
    if (hash != std::string::npos) line_.erase(hash);
    tokens_ = detail::split_tokens(line_);
    return true;
  }

  void read_title(Packing* p) {
    if (!reader_.next(&line_))
      throw FileError(name_, 1, "empty file: expected a LAMMPS data file's title line");
    const std::string units = title_units(line_);
    if (!units.empty() && units != "si")
      fail("the title says 'units = " + units +
           "': granpack reads data files in LAMMPS units si (m, kg, s); convert with LAMMPS "
           "(units si, read_data, write_data) first");
    detail::read_granpack_lammps_title(line_, name_, reader_.line_number(), p);
  }

  static bool is_section(const std::string& s) {
    static const char* const known[] = {
        "Atoms",       "Velocities",   "Masses",       "Ellipsoids",     "Lines",
        "Triangles",   "Bodies",       "Bonds",        "Angles",         "Dihedrals",
        "Impropers",   "Pair Coeffs",  "PairIJ Coeffs", "Bond Coeffs",   "Angle Coeffs",
        "Dihedral Coeffs", "Improper Coeffs", "BondBond Coeffs", "BondAngle Coeffs",
        "MiddleBondTorsion Coeffs", "EndBondTorsion Coeffs", "AngleTorsion Coeffs",
        "AngleAngleTorsion Coeffs", "BondBond13 Coeffs", "AngleAngle Coeffs"};
    for (const char* k : known)
      if (s == k) return true;
    return false;
  }

  // The header keywords of what granpack does not model (LAMMPS read_data).
  static bool is_other_count(const std::string& keyword) {
    static const char* const known[] = {
        "bonds", "angles", "dihedrals", "impropers", "ellipsoids", "lines", "triangles",
        "bodies", "bond types", "angle types", "dihedral types", "improper types",
        "extra bond per atom", "extra angle per atom", "extra dihedral per atom",
        "extra improper per atom", "extra special per atom", "crossterms"};
    for (const char* k : known)
      if (keyword == k) return true;
    return false;
  }

  std::string joined_tokens() const {
    std::string s;
    for (std::string_view t : tokens_) {
      if (!s.empty()) s += ' ';
      s += t;
    }
    return s;
  }

  // Header lines up to the first section keyword (returned; "" at the end of the file).
  std::string read_header(Packing* p) {
    bool box[3] = {false, false, false};
    bool have_atoms = false, have_types = false, have_tilt = false;
    static const char* const axis_words[3][2] = {{"xlo", "xhi"}, {"ylo", "yhi"}, {"zlo", "zhi"}};
    while (next_line()) {
      if (tokens_.empty()) continue;
      const std::string s = joined_tokens();
      if (is_section(s)) {
        if (!have_atoms) fail("section '" + s + "' before the header's 'N atoms' line");
        for (int a = 0; a < 3; ++a)
          if (!box[a])
            fail(std::string("the header lacks the '") + axis_words[a][0] + " " +
                 axis_words[a][1] + "' line (a periodic box is required)");
        section_comment_ = comment_;
        // Atoms, Velocities and the per-type sections: the size bound follows from the counts.
        reader_.allow_rows(2 * atom_count_ + atom_types_);
        return s;
      }
      const std::size_t n = tokens_.size();
      if (n == 2 && tokens_[1] == "atoms") {
        const long v = integer(tokens_[0], "atoms");
        if (v < 0 || v > INT_MAX) fail("number of atoms " + std::to_string(v) + " is out of range");
        if (have_atoms) fail("the 'atoms' line is given twice");
        atom_count_ = v;
        have_atoms = true;
        continue;
      }
      if (n == 3 && tokens_[1] == "atom" && tokens_[2] == "types") {
        if (have_types) fail("the 'atom types' line is given twice");
        have_types = true;
        atom_types_ = integer(tokens_[0], "atom types");
        if (atom_types_ < 1 || atom_types_ > 1000000)
          fail("number of atom types " + std::to_string(atom_types_) + " is out of range");
        continue;
      }
      bool axis = false;
      for (int a = 0; a < 3 && !axis; ++a) {
        if (n == 4 && tokens_[2] == axis_words[a][0] && tokens_[3] == axis_words[a][1]) {
          const std::string field = std::string(axis_words[a][0]) + " " + axis_words[a][1];
          if (box[a]) fail("the '" + field + "' line is given twice");
          const double lo = number(tokens_[0], field), hi = number(tokens_[1], field);
          if (!(hi > lo)) fail(field + ": " + format_double(lo) + " " + format_double(hi) + ": must have hi > lo");
          origin_[a] = lo;
          p->cell.length[a] = hi - lo;
          box[a] = true;
          axis = true;
        }
      }
      if (axis) continue;
      if (n == 6 && tokens_[3] == "xy" && tokens_[4] == "xz" && tokens_[5] == "yz") {
        if (have_tilt) fail("the 'xy xz yz' line is given twice");
        have_tilt = true;
        for (int k = 0; k < 3; ++k)
          if (number(tokens_[k], "xy xz yz") != 0.0)
            fail("tilted box (xy xz yz = " + std::string(tokens_[0]) + " " + std::string(tokens_[1]) +
                 " " + std::string(tokens_[2]) + "): granpack supports rectangular cells only");
        continue;
      }
      // Other counts (bonds, ellipsoids, extra bond per atom, ...): only 0 is supported.
      long count;
      if (n >= 2 && is_other_count(s.substr(s.find(' ') + 1)) &&
          detail::parse_long(tokens_[0], &count)) {
        if (count != 0)
          fail("'" + s + "': granpack reads sphere packings only (no bonds, angles, "
               "ellipsoids, lines, triangles or bodies)");
        continue;
      }
      fail("unknown header line '" + s + "'");
    }
    fail("unexpected end of file: no 'Atoms' section");
  }

  // After a section keyword: the next `count` non-blank lines.
  bool next_entry(const std::string& section, long k, long count) {
    while (next_line())
      if (!tokens_.empty()) return true;
    fail("unexpected end of file in section '" + section + "': expected " +
         std::to_string(count) + " entries, found " + std::to_string(k));
  }

  void skip_entries(const std::string& section, long count) {
    for (long k = 0; k < count; ++k) {
      next_entry(section, k, count);
      if (is_section(joined_tokens()))
        fail("section '" + joined_tokens() + "' inside '" + section + "': expected " +
             std::to_string(count) + " entries, found " + std::to_string(k));
    }
  }

  void read_atoms(std::vector<detail::LammpsAtom>* atoms) {
    const auto hint = detail::split_tokens(section_comment_);
    if (!hint.empty() && hint[0] != "sphere")
      fail("Atoms in atom_style '" + std::string(hint[0]) +
           "': granpack reads atom_style sphere (id type diameter density x y z)");
    atoms->reserve(static_cast<std::size_t>(std::min(atom_count_, 1L << 20)));
    for (long k = 0; k < atom_count_; ++k) {
      next_entry("Atoms", k, atom_count_);
      if (tokens_.size() != 7 && tokens_.size() != 10)
        fail("Atoms: expected 7 fields (id type diameter density x y z) or 10 (with image "
             "flags), found " + std::to_string(tokens_.size()));
      detail::LammpsAtom a;
      a.line = reader_.line_number();
      a.id = integer(tokens_[0], "atom id");
      if (a.id < 1) fail("atom id " + std::to_string(a.id) + ": ids must be positive");
      const std::string what = "atom id " + std::to_string(a.id);
      integer(tokens_[1], what + " type");
      const double diameter = number(tokens_[2], what + " diameter");
      if (!(diameter > 0.0))
        fail(what + ": diameter " + std::string(tokens_[2]) +
             ": granpack needs finite spheres (diameter > 0)");
      a.radius = 0.5 * diameter;
      a.density = number(tokens_[3], what + " density");
      if (!(a.density > 0.0)) fail(what + ": density " + std::string(tokens_[3]) + " must be > 0");
      a.position = Vec3(number(tokens_[4], what + " x"), number(tokens_[5], what + " y"),
                        number(tokens_[6], what + " z"));
      atoms->push_back(a);
    }
    std::vector<std::pair<long, long>> ids;  // (id, line)
    ids.reserve(atoms->size());
    for (const detail::LammpsAtom& a : *atoms) ids.push_back({a.id, a.line});
    std::sort(ids.begin(), ids.end());
    for (std::size_t k = 1; k < ids.size(); ++k)
      if (ids[k].first == ids[k - 1].first)
        throw FileError(name_, ids[k].second,
                        "atom id " + std::to_string(ids[k].first) + " is given twice (also line " +
                            std::to_string(ids[k - 1].second) + ")");
  }

  void read_velocities(std::vector<detail::LammpsAtom>* atoms) {
    // Atoms are still in file order; index them by id.
    std::vector<std::pair<long, std::size_t>> by_id;
    by_id.reserve(atoms->size());
    for (std::size_t k = 0; k < atoms->size(); ++k) by_id.push_back({(*atoms)[k].id, k});
    std::sort(by_id.begin(), by_id.end());
    std::vector<char> seen(atoms->size(), 0);
    for (long k = 0; k < atom_count_; ++k) {
      next_entry("Velocities", k, atom_count_);
      if (tokens_.size() != 7)
        fail("Velocities: expected 7 fields (id vx vy vz wx wy wz, atom_style sphere), found " +
             std::to_string(tokens_.size()));
      const long id = integer(tokens_[0], "atom id");
      const auto it = std::lower_bound(by_id.begin(), by_id.end(), std::make_pair(id, std::size_t{0}));
      if (it == by_id.end() || it->first != id)
        fail("Velocities: atom id " + std::to_string(id) + " is not in the Atoms section");
      if (seen[it->second]++) fail("Velocities: atom id " + std::to_string(id) + " is given twice");
      detail::LammpsAtom& a = (*atoms)[it->second];
      const std::string what = "atom id " + std::to_string(id);
      a.velocity = Vec3(number(tokens_[1], what + " vx"), number(tokens_[2], what + " vy"),
                        number(tokens_[3], what + " vz"));
      a.angular_velocity = Vec3(number(tokens_[4], what + " wx"), number(tokens_[5], what + " wy"),
                                number(tokens_[6], what + " wz"));
    }
  }

  // The next section keyword after a section's entries; "" at the end of the file.
  std::string next_section() {
    while (next_line()) {
      if (tokens_.empty()) continue;
      const std::string s = joined_tokens();
      if (!is_section(s)) fail("expected a section keyword (Atoms, Velocities, ...), found '" + s + "'");
      section_comment_ = comment_;
      return s;
    }
    return "";
  }

  std::string line_, comment_, section_comment_;
  std::vector<std::string_view> tokens_;
  long atom_count_ = 0;
  long atom_types_ = 1;
  Vec3 origin_ = Vec3::Zero();
};

}  // namespace

void write_lammps_data(const Packing& p, std::ostream& out) {
  const std::size_t n = p.radius.size();
  p.require_equal_sizes("cannot write a LAMMPS data file: ");
  const Vec3& L = p.cell.length;
  std::string text = detail::granpack_lammps_title(p) + "\n\n" + std::to_string(n) +
                     " atoms\n1 atom types\n\n0 " + format_double(L[0]) + " xlo xhi\n0 " +
                     format_double(L[1]) + " ylo yhi\n0 " + format_double(L[2]) +
                     " zlo zhi\n\nAtoms # sphere\n\n";
  out << text;
  bool moving = false;
  for (std::size_t k = 0; k < n; ++k) {
    const double density = p.material.density;
    out << (k + 1) << " 1 " << format_double(2.0 * p.radius[k]) << ' ' << format_double(density)
        << ' ' << detail::format_vec3(p.position[k]) << '\n';
    moving = moving || !(p.velocity[k].array() == 0.0).all() ||
             !(p.angular_velocity[k].array() == 0.0).all();
  }
  if (!moving && (p.cell.strain_rate.array() == 0.0).all()) return;
  out << "\nVelocities\n\n";
  for (std::size_t k = 0; k < n; ++k)
    out << (k + 1) << ' ' << detail::format_vec3(detail::lab_velocity(p, static_cast<int>(k))) << ' '
        << detail::format_vec3(p.angular_velocity[k]) << '\n';
}

Packing read_lammps_data(std::istream& in, const std::string& name) {
  return DataParser(in, name).parse();
}

}  // namespace granpack
