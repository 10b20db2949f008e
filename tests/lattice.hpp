#pragma once
// Small hand-built packings for the physics tests.
#include <cmath>

#include "model/packing.hpp"

namespace granpack::test {

// Face-centred cubic lattice, `cells` cubic unit cells per side, nearest-neighbour distance
// `spacing` (touching at spacing = diameter), grains of the given diameter.
inline Packing fcc_lattice(int cells, double diameter, double spacing) {
  Packing p;
  const double A = spacing * std::sqrt(2.0);  // cubic lattice constant
  const Vec3 basis[4] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  p.resize(4 * cells * cells * cells);
  int k = 0;
  for (int x = 0; x < cells; ++x)
    for (int y = 0; y < cells; ++y)
      for (int z = 0; z < cells; ++z)
        for (const Vec3& b : basis) {
          p.position[k] = A * (Vec3(x, y, z) + b + Vec3::Constant(0.25));
          p.radius[k] = 0.5 * diameter;
          ++k;
        }
  p.cell.length = Vec3::Constant(A * cells);
  return p;
}

// Simple cubic lattice of m^3 grains of the given diameter at spacing `spacing` in a
// periodic cube of side m spacing: 3 m^3 contacts when spacing < diameter.
inline Packing simple_cubic_lattice(int m, double diameter, double spacing, double friction) {
  Packing p;
  p.material.friction = friction;
  p.cell.length = Vec3::Constant(m * spacing);
  p.resize(m * m * m);
  int k = 0;
  for (int x = 0; x < m; ++x)
    for (int y = 0; y < m; ++y)
      for (int z = 0; z < m; ++z) {
        p.position[k] = spacing * Vec3(x + 0.5, y + 0.5, z + 0.5);
        p.radius[k++] = 0.5 * diameter;
      }
  return p;
}

}  // namespace granpack::test
