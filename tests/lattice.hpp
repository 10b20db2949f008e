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

}  // namespace granpack::test
