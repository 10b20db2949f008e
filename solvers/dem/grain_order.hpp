#pragma once
// The DEM's working order of the grains: sorted along a Morton (Z-order) curve through the
// periodic cell, so that grains close in space are close in memory. The pair list is sorted
// by (i, j), so its loop then reads the data of each grain's neighbours from cache lines it
// has just read, instead of from anywhere in arrays of n grains (which stop fitting in the
// caches as n grows). The user's numbering is restored whenever a state leaves the solver.
#include <vector>

#include "model/cell.hpp"
#include "model/packing.hpp"
#include "model/vec.hpp"

namespace granpack {

// The grains sorted by the Morton code of their position folded into the cell, each axis
// cut into 2^10 slabs (old_of_new[new grain] = old grain). Ties keep the old order, so the
// result depends on the positions only.
std::vector<int> morton_order(const std::vector<Vec3>& position, const Cell& cell);

// q with q[p[k]] = k.
std::vector<int> inverse_permutation(const std::vector<int>& p);

// v[k] <- v[old_of_new[k]] (v empty: left empty).
template <class T>
void permute(std::vector<T>& v, const std::vector<int>& old_of_new) {
  if (v.empty()) return;
  std::vector<T> out(old_of_new.size());
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = v[old_of_new[k]];
  v.swap(out);
}

// The packing's grains renumbered: grain k becomes old grain old_of_new[k] (positions and
// their fine parts, velocities, spins, radii), and the contact rows relabelled to match.
void renumber_grains(Packing& p, const std::vector<int>& old_of_new);

}  // namespace granpack
