#include "model/packing.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "model/errors.hpp"
#include "model/fine_position.hpp"

namespace granpack {

void Packing::resize(int n) {
  position.assign(n, Vec3::Zero());
  velocity.assign(n, Vec3::Zero());
  angular_velocity.assign(n, Vec3::Zero());
  radius.assign(n, 0.0);
  position_fine.clear();
  cell.length_fine.setZero();
}

Vec3 Packing::separation(int i, int j, Vec3* low) const {
  const Vec3& xi = position[i];
  const Vec3& xj = position[j];
  const bool fine_parts = !position_fine.empty();
  Vec3 r, lo;
  for (int a = 0; a < 3; ++a)
    r[a] = fine::separation(xi[a], fine_parts ? position_fine[i][a] : 0.0, xj[a],
                            fine_parts ? position_fine[j][a] : 0.0, cell.length[a],
                            cell.length_fine[a], lo[a]);
  if (low) *low = lo;
  return r;
}

double Packing::overlap(int i, int j, Vec3& r) const {
  Vec3 lo;
  r = separation(i, j, &lo);
  return fine::overlap(r, lo, radius[i], radius[j]);
}

double Packing::mean_diameter() const {
  double s = 0.0;
  for (double r : radius) s += 2.0 * r;
  return radius.empty() ? 0.0 : s / radius.size();
}

double Packing::mean_mass() const {
  double s = 0.0;
  for (int k = 0; k < size(); ++k) s += mass(k);
  return radius.empty() ? 0.0 : s / radius.size();
}

double Packing::solid_volume() const {
  double s = 0.0;
  for (double r : radius) s += (4.0 / 3.0) * M_PI * r * r * r;
  return s;
}

void Packing::require_equal_sizes(const std::string& context) const {
  const std::size_t n = radius.size();
  if (position.size() == n && velocity.size() == n && angular_velocity.size() == n) return;
  throw InputError(context + "packing arrays disagree in length (" +
                   std::to_string(position.size()) + " positions, " +
                   std::to_string(velocity.size()) + " velocities, " +
                   std::to_string(angular_velocity.size()) + " angular velocities, " +
                   std::to_string(n) + " radii)");
}

namespace {
std::string grain_text(std::size_t k) { return "grain " + std::to_string(k); }
}  // namespace

// The cell and the recorded pressure: finite lengths, strain rates and pressure (a
// non-finite one would make every criterion at P pass or fail by accident).
void Packing::validate_cell() const {
  for (int a = 0; a < 3; ++a) {
    const std::string axis = std::to_string(a + 1);
    require_range("cell length L" + axis, cell.length[a], 0.0, INFINITY, false);
    require_range("cell strain rate " + axis, cell.strain_rate[a], -INFINITY, INFINITY, false);
  }
  require_range("pressure", pressure, 0.0, INFINITY, true);
}

void Packing::validate() const {
  material.validate();
  const std::size_t n = radius.size();
  if (n == 0) throw InputError("packing has no grains");
  require_equal_sizes();
  validate_cell();
  // The sub-ulp parts must be sub-ulp: a few ulp(L) at most (Newton writes |.| <= ulp/2;
  // a fold can leave up to ulp(L)). Anything larger is a corrupt or hand-made file whose
  // rounded and precise geometries would disagree.
  auto ulp_of = [](double x) { return std::nextafter(std::fabs(x), INFINITY) - std::fabs(x); };
  for (int a = 0; a < 3; ++a)
    if (!(std::fabs(cell.length_fine[a]) <= 4.0 * ulp_of(cell.length[a])))
      throw InputError("fine cell length " + std::to_string(a + 1) + " = " +
                       format_number(cell.length_fine[a]) +
                       " m is not below a few ulp of the length (at most 4 ulp(L))");
  if (!position_fine.empty() && position_fine.size() != n)
    throw InputError("packing has " + std::to_string(position_fine.size()) +
                     " fine positions for " + std::to_string(n) + " grains");
  double rmax = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!(radius[k] > 0.0) || !std::isfinite(radius[k]))
      throw InputError(grain_text(k) + ": radius " + format_number(radius[k]) +
                       " must be positive and finite");
    if (!position_fine.empty())
      for (int a = 0; a < 3; ++a)
        if (!(std::fabs(position_fine[k][a]) <= 4.0 * ulp_of(cell.length[a])))
          throw InputError(grain_text(k) + ": fine position " + format_number(position_fine[k][a]) +
                           " m is not below a few ulp of the cell length (at most 4 ulp(L))");
    if (!position[k].allFinite() || !velocity[k].allFinite() ||
        !angular_velocity[k].allFinite())
      throw InputError(grain_text(k) + ": non-finite position or velocity");
    // Folding x into [0, L) loses every digit of x when |x| >> L: a grain that far out is
    // a corrupt file, not a position (kMaxCellsAway cell lengths).
    if ((position[k].cwiseAbs().array() > kMaxCellsAway * cell.length.array()).any())
      throw InputError(grain_text(k) + ": position (" + format_number(position[k][0]) + ", " +
                       format_number(position[k][1]) + ", " + format_number(position[k][2]) +
                       ") m is more than " + format_number(kMaxCellsAway) +
                       " cell lengths from the cell");
    rmax = std::max(rmax, radius[k]);
  }
  for (int a = 0; a < 3; ++a)
    if (!(cell.length[a] > 4.0 * rmax))
      throw InputError("cell length L" + std::to_string(a + 1) + " = " +
                       format_number(cell.length[a]) +
                       " m must exceed two largest diameters (" +
                       format_number(4.0 * rmax) + " m) for minimum-image contacts");
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    const int a = contacts.i[c], b = contacts.j[c];
    if (a < 0 || b < 0 || a >= static_cast<int>(n) || b >= static_cast<int>(n) || a >= b)
      throw InputError("contact " + std::to_string(c) + ": grains (" + std::to_string(a) +
                       ", " + std::to_string(b) + ") must satisfy 0 <= i < j < n");
  }
}

}  // namespace granpack
