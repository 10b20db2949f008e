#pragma once
// Periodic rectangular cell with lengths L_alpha along the axes (paper section II.B).
//
// Only diagonal stress control is needed (isotropic pressure cycles), so the cell is kept
// diagonal: a length per axis and a strain rate per axis, eps_dot_alpha = dL_alpha/dt / L_alpha.
// That keeps minimum-image arithmetic to three divisions; a full 3x3 cell would touch
// only this file and the cell equation of motion in solvers/dem.
#include <cmath>

#include "model/vec.hpp"

namespace granpack {

struct Cell {
  Vec3 length = Vec3::Ones();       // L_1, L_2, L_3, m
  // Sub-ulp part of the lengths, m (the cell is length + length_fine; |.| <= ulp(L) / 2).
  // Zero except after a Newton refinement: it goes with Packing::position_fine, since a
  // rounded L would put ulp(L) back into every contact across the boundary.
  Vec3 length_fine = Vec3::Zero();
  Vec3 strain_rate = Vec3::Zero();  // eps_dot_alpha, 1/s (positive = expansion)

  double volume() const { return length.prod(); }

  // Minimum-image separation vector x_j - x_i.
  Vec3 minimum_image(const Vec3& d) const {
    Vec3 r = d;
    for (int a = 0; a < 3; ++a) r[a] -= length[a] * nearest_integer(r[a] / length[a]);
    return r;
  }
  // The same with the reciprocal lengths 1/L_alpha (1/m, `inverse_length()`) formed once
  // for a loop: a product where minimum_image divides. The shift is the same integer
  // multiple of L_alpha, so the same r, unless r_alpha / L_alpha is within an ulp of a half
  // integer (|r_alpha| ~ L_alpha / 2, where either image is as near).
  Vec3 inverse_length() const { return length.cwiseInverse(); }
  Vec3 minimum_image(const Vec3& d, const Vec3& inv_length) const {
    Vec3 r = d;
    for (int a = 0; a < 3; ++a) r[a] -= length[a] * nearest_integer(r[a] * inv_length[a]);
    return r;
  }

  // Position folded into [0, L_alpha).
  Vec3 wrap(const Vec3& x) const {
    Vec3 w = x;
    for (int a = 0; a < 3; ++a) {
      w[a] -= length[a] * std::floor(w[a] / length[a]);
      if (w[a] >= length[a]) w[a] = 0.0;  // -tiny folds to L exactly; keep [0, L)
    }
    return w;
  }
};

}  // namespace granpack
