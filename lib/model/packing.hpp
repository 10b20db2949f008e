#pragma once
// A packing: grains (struct of arrays), the periodic cell, the material, the contact
// history, and the pressure it was last brought to. SI units throughout.
#include <cmath>
#include <string>
#include <vector>

#include "contact/contact_store.hpp"
#include "model/cell.hpp"
#include "model/material.hpp"
#include "model/vec.hpp"

namespace granpack {

struct Packing {
  Cell cell;
  Material material;
  double pressure = 0.0;  // target pressure P of the last relaxation, Pa (0: unknown)

  std::vector<Vec3> position;          // m, folded into the cell
  // Sub-ulp part of the positions, m: grain k is at position[k] + position_fine[k], with
  // |position_fine| <= ulp(position) / 2 (model/fine_position.hpp). Empty (= zero) except
  // after a Newton refinement, which needs it to get below the round-off floor of double
  // positions; the DEM and the minimisers drop it when they move grains.
  std::vector<Vec3> position_fine;
  std::vector<Vec3> velocity;          // fluctuating velocity u_i (affine part excluded), m/s
  std::vector<Vec3> angular_velocity;  // rad/s
  std::vector<double> radius;          // m

  ContactStore contacts;  // tangential history of the touching pairs

  int size() const { return static_cast<int>(radius.size()); }
  void resize(int n);

  double mass(int k) const {
    return material.density * (4.0 / 3.0) * M_PI * radius[k] * radius[k] * radius[k];
  }
  // Moment of inertia of a solid sphere, 2/5 m R^2.
  double inertia(int k) const { return 0.4 * mass(k) * radius[k] * radius[k]; }

  // Minimum-image separation x_j - x_i with the sub-ulp parts (fine::separation): error
  // ~ ulp(|x_j - x_i|) instead of ulp(L); `low` (if given) receives its rounding. The
  // contact geometry of the static analyses and of Newton; the DEM uses
  // Cell::minimum_image of the rounded positions.
  Vec3 separation(int i, int j, Vec3* low = nullptr) const;
  // Overlap h = R_i + R_j - |r_ij| to ~ulp(h) (fine::overlap); r receives r_ij.
  double overlap(int i, int j, Vec3& r) const;
  bool has_fine_positions() const { return !position_fine.empty(); }

  double mean_diameter() const;
  double mean_mass() const;
  double solid_volume() const;
  double solid_fraction() const { return solid_volume() / cell.volume(); }

  // Throws InputError "<context>packing arrays disagree in length (N positions, N
  // velocities, N angular velocities, N radii)" unless the per-grain arrays have one size
  // (the writers' check; validate() makes it too).
  void require_equal_sizes(const std::string& context = "") const;
  // Throws InputError on sizes that disagree, non-positive radii, a cell shorter than
  // two largest diameters, a non-finite (or negative) pressure, cell length or strain rate,
  // non-finite material constants, positions farther than kMaxCellsAway cell lengths
  // from the cell, or contact rows out of range.
  void validate() const;
  // The cell and pressure part of validate().
  void validate_cell() const;
  static constexpr double kMaxCellsAway = 1e6;
};

}  // namespace granpack
