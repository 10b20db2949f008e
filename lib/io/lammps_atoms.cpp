#include "io/lammps_atoms.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "io/text_fields.hpp"
#include "model/errors.hpp"

namespace granpack::detail {
namespace {

constexpr const char* kTitlePrefix = "granpack state:";

std::string trim(std::string_view s) {
  const auto tokens = split_tokens(s);
  std::string out;
  for (std::string_view t : tokens) {
    if (!out.empty()) out += ' ';
    out += t;
  }
  return out;
}

}  // namespace

void fill_grains_from_lammps(std::vector<LammpsAtom>& atoms, const Vec3& origin,
                             const std::string& name, Packing* p) {
  std::sort(atoms.begin(), atoms.end(),
            [](const LammpsAtom& a, const LammpsAtom& b) { return a.id < b.id; });
  for (std::size_t k = 1; k < atoms.size(); ++k)
    if (atoms[k].id == atoms[k - 1].id)
      throw FileError(name, std::max(atoms[k].line, atoms[k - 1].line),
                      "atom id " + std::to_string(atoms[k].id) + " is given twice (also line " +
                          std::to_string(std::min(atoms[k].line, atoms[k - 1].line)) + ")");
  const LammpsAtom* first_density = nullptr;
  for (const LammpsAtom& a : atoms) {
    if (a.density <= 0.0) continue;
    if (!first_density) {
      first_density = &a;
    } else if (std::abs(a.density - first_density->density) > 1e-9 * first_density->density) {
      throw FileError(name, a.line,
                      "atom id " + std::to_string(a.id) + ": density " + format_double(a.density) +
                          " kg/m^3 differs from atom id " + std::to_string(first_density->id) +
                          "'s " + format_double(first_density->density) +
                          " (line " + std::to_string(first_density->line) +
                          "): granpack has one material, of one density");
    }
  }
  if (first_density) p->material.density = first_density->density;
  const int n = static_cast<int>(atoms.size());
  p->resize(n);
  for (int k = 0; k < n; ++k) {
    const LammpsAtom& a = atoms[k];
    const Vec3 x = a.position - origin;
    Vec3 folded = p->cell.wrap(x);
    for (int d = 0; d < 3; ++d)  // in-range coordinates are kept bit for bit
      if (x[d] >= 0.0 && x[d] < p->cell.length[d]) folded[d] = x[d];
    p->position[k] = folded;
    p->radius[k] = a.radius;
    const Vec3& e = p->cell.strain_rate;
    for (int d = 0; d < 3; ++d)  // e = 0 keeps the bits (-0 + 0 would be +0)
      p->velocity[k][d] = e[d] == 0.0 ? a.velocity[d] : a.velocity[d] - e[d] * folded[d];
    p->angular_velocity[k] = a.angular_velocity;
  }
}

Vec3 lab_velocity(const Packing& p, int k) {
  const Vec3& e = p.cell.strain_rate;
  Vec3 v = p.velocity[k];
  for (int d = 0; d < 3; ++d)
    if (e[d] != 0.0) v[d] += e[d] * p.position[k][d];
  return v;
}

std::string granpack_lammps_title(const Packing& p) {
  const Vec3& e = p.cell.strain_rate;
  return std::string(kTitlePrefix) + " units = si, pressure = " + format_double(p.pressure) +
         ", young = " + format_double(p.material.young) +
         ", poisson = " + format_double(p.material.poisson) +
         ", friction = " + format_double(p.material.friction) +
         ", damping = " + format_double(p.material.damping) + ", strain_rate = " +
         format_double(e[0]) + ' ' + format_double(e[1]) + ' ' + format_double(e[2]);
}

bool read_granpack_lammps_title(const std::string& title, const std::string& name, long line,
                                Packing* p) {
  const std::string_view t(title);
  const std::size_t start = t.find(kTitlePrefix);
  if (start == std::string_view::npos) return false;
  std::string_view rest = t.substr(start + std::string_view(kTitlePrefix).size());
  std::vector<std::string> seen;
  while (!rest.empty()) {
    const std::size_t comma = rest.find(',');
    const std::string_view item = rest.substr(0, comma);
    rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
    const std::size_t eq = item.find('=');
    if (eq == std::string_view::npos) continue;
    const std::string key = to_lower(trim(item.substr(0, eq)));
    if (std::find(seen.begin(), seen.end(), key) != seen.end())
      throw FileError(name, line, "title: '" + key + "' is given twice");
    seen.push_back(key);
    const std::string value = trim(item.substr(eq + 1));
    const auto tokens = split_tokens(value);
    auto number = [&](std::string_view token) { return number_field(token, "title: " + key, name, line); };
    if (key == "units") {
      // Checked by the readers (they also read LAMMPS's own titles).
    } else if (key == "strain_rate") {
      if (tokens.size() != 3)
        throw FileError(name, line, "title: strain_rate: expected 3 numbers, found " +
                                        std::to_string(tokens.size()));
      p->cell.strain_rate = Vec3(number(tokens[0]), number(tokens[1]), number(tokens[2]));
    } else if (tokens.size() == 1) {
      if (key == "pressure") p->pressure = number(tokens[0]);
      else if (key == "young") p->material.young = number(tokens[0]);
      else if (key == "poisson") p->material.poisson = number(tokens[0]);
      else if (key == "friction") p->material.friction = number(tokens[0]);
      else if (key == "damping") p->material.damping = number(tokens[0]);
    }
  }
  return true;
}

}  // namespace granpack::detail
