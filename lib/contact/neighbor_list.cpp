#include "contact/neighbor_list.hpp"

#include <algorithm>
#include <cmath>

namespace granpack {

void NeighborList::build(const std::vector<Vec3>& position, const std::vector<double>& radius,
                         const Cell& cell, double skin) {
  const int n = static_cast<int>(position.size());
  double rmax = 0.0;
  for (double r : radius) rmax = std::max(rmax, r);
  const double reach = 2.0 * rmax + skin;  // largest centre distance that can be listed

  // Bins per axis, counted in double: a run that blows up (a cell of -1e93, UBSan's
  // finding in cli.write_never_destroys) must reach its runaway guard, not convert an
  // out-of-range double to int. 256 bins per axis at most (bins wider than reach stay exact).
  int nb[3];
  for (int a = 0; a < 3; ++a) {
    const double bins = cell.length[a] / reach;
    nb[a] = bins >= 1.0 ? static_cast<int>(std::min(bins, 256.0)) : 1;
  }
  scratch_.clear();

  auto consider = [&](int p, int q) {
    const int i = std::min(p, q), j = std::max(p, q);
    const Vec3 r = cell.minimum_image(position[j] - position[i]);
    const double cut = radius[i] + radius[j] + skin;
    if (r.squaredNorm() < cut * cut) scratch_.emplace_back(i, j);
  };

  if (nb[0] < 3 || nb[1] < 3 || nb[2] < 3) {
    // Box too small for a 27-bin stencil without double counting: all pairs.
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) consider(i, j);
  } else {
    const int nbins = nb[0] * nb[1] * nb[2];
    bin_head_.assign(nbins, -1);
    bin_next_.resize(n);
    std::vector<int> bin_of(n);
    auto coord = [&](double x, int a) {
      double s = x / cell.length[a];
      s -= std::floor(s);
      if (!(s >= 0.0)) s = 0.0;  // a non-finite coordinate: any bin, not an undefined cast
      return std::min(nb[a] - 1, static_cast<int>(s * nb[a]));
    };
    for (int k = 0; k < n; ++k) {
      const int b = (coord(position[k][0], 0) * nb[1] + coord(position[k][1], 1)) * nb[2] +
                    coord(position[k][2], 2);
      bin_of[k] = b;
      bin_next_[k] = bin_head_[b];
      bin_head_[b] = k;
    }
    for (int bx = 0; bx < nb[0]; ++bx)
      for (int by = 0; by < nb[1]; ++by)
        for (int bz = 0; bz < nb[2]; ++bz) {
          const int b = (bx * nb[1] + by) * nb[2] + bz;
          // Half stencil: the bin itself and 13 of its 26 neighbours.
          for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
              for (int dz = -1; dz <= 1; ++dz) {
                const int code = (dx + 1) * 9 + (dy + 1) * 3 + (dz + 1);
                if (code < 13) continue;
                const int ox = (bx + dx + nb[0]) % nb[0], oy = (by + dy + nb[1]) % nb[1],
                          oz = (bz + dz + nb[2]) % nb[2];
                const int o = (ox * nb[1] + oy) * nb[2] + oz;
                for (int p = bin_head_[b]; p >= 0; p = bin_next_[p])
                  for (int q = (o == b ? bin_next_[p] : bin_head_[o]); q >= 0; q = bin_next_[q])
                    consider(p, q);
              }
        }
  }
  std::sort(scratch_.begin(), scratch_.end());
  first_.resize(scratch_.size());
  second_.resize(scratch_.size());
  for (std::size_t k = 0; k < scratch_.size(); ++k) {
    first_[k] = scratch_[k].first;
    second_[k] = scratch_[k].second;
  }
}

}  // namespace granpack
