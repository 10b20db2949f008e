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

  double mean_diameter() const;
  double mean_mass() const;
  double solid_volume() const;
  double solid_fraction() const { return solid_volume() / cell.volume(); }

  // Throws InputError on sizes that disagree, non-positive radii, a cell shorter than
  // two largest diameters, or contact rows out of range.
  void validate() const;
};

}  // namespace granpack
