#include "quasistatic/stiffness_pattern.hpp"

#include <algorithm>

namespace granpack {

void StiffnessPattern::build(const std::vector<int>& first, const std::vector<int>& size,
                             int n_dofs, const std::vector<int>& pairs_i,
                             const std::vector<int>& pairs_j, const std::vector<char>& touching,
                             Eigen::SparseMatrix<double>& K) {
  const int n = static_cast<int>(first.size());
  const std::size_t m = pairs_i.size();
  touching_ = touching;
  auto coupled = [&](std::size_t c) {
    return touching[c] && size[pairs_i[c]] > 0 && size[pairs_j[c]] > 0 && pairs_i[c] != pairs_j[c];
  };
  // Coupled grains of each grain, itself included (CSR by counting).
  nb_start_.assign(n + 1, 0);
  for (int k = 0; k < n; ++k)
    if (size[k] > 0) nb_start_[k + 1] = 1;
  for (std::size_t c = 0; c < m; ++c)
    if (coupled(c)) {
      ++nb_start_[pairs_i[c] + 1];
      ++nb_start_[pairs_j[c] + 1];
    }
  for (int k = 0; k < n; ++k) nb_start_[k + 1] += nb_start_[k];
  nb_.assign(nb_start_[n], 0);
  std::vector<int> fill(nb_start_.begin(), nb_start_.end() - 1);
  for (int k = 0; k < n; ++k)
    if (size[k] > 0) nb_[fill[k]++] = k;
  for (std::size_t c = 0; c < m; ++c)
    if (coupled(c)) {
      nb_[fill[pairs_i[c]]++] = pairs_j[c];
      nb_[fill[pairs_j[c]]++] = pairs_i[c];
    }
  // Sorted, duplicates (two candidate rows of one pair) removed by marking them -1 in
  // place: the offsets then point at the first copy.
  nb_off_.assign(nb_.size(), 0);
  cell_off_.assign(n, 0);
  for (int k = 0; k < n; ++k) {
    std::sort(nb_.begin() + nb_start_[k], nb_.begin() + nb_start_[k + 1]);
    int off = 0;
    for (int q = nb_start_[k]; q < nb_start_[k + 1]; ++q) {
      nb_off_[q] = off;
      if (q > nb_start_[k] && nb_[q] == nb_[q - 1]) {
        nb_off_[q] = nb_off_[q - 1];
        continue;
      }
      off += size[nb_[q]];
    }
    cell_off_[k] = off;
  }
  auto offset = [&](int g, int h) {
    const auto b = nb_.begin() + nb_start_[g], e = nb_.begin() + nb_start_[g + 1];
    const auto it = std::lower_bound(b, e, h);
    return it != e && *it == h ? nb_off_[it - nb_.begin()] : -1;
  };
  pair_off_.assign(m, {-1, -1, -1, -1});
  for (std::size_t c = 0; c < m; ++c) {
    const int i = pairs_i[c], j = pairs_j[c];
    if (!touching[c]) continue;
    auto& o = pair_off_[c];
    if (size[i] > 0) o[0] = offset(i, i);
    if (size[j] > 0) o[3] = offset(j, j);
    if (coupled(c)) {
      o[1] = offset(i, j);
      o[2] = offset(j, i);
    }
  }

  // Compressed column storage: grain columns (in dof order), then the 3 dense cell columns.
  long nnz = 3L * n_dofs;
  for (int k = 0; k < n; ++k) nnz += static_cast<long>(size[k]) * (cell_off_[k] + 3);
  K.resize(n_dofs, n_dofs);
  K.resizeNonZeros(nnz);
  int* outer = K.outerIndexPtr();
  int* inner = K.innerIndexPtr();
  int col = 0, pos = 0;
  const int edof = n_dofs - 3;
  for (int k = 0; k < n; ++k) {
    for (int q = 0; q < size[k]; ++q) {
      outer[col++] = pos;
      for (int s = nb_start_[k]; s < nb_start_[k + 1]; ++s) {
        if (s > nb_start_[k] && nb_[s] == nb_[s - 1]) continue;
        for (int r = 0; r < size[nb_[s]]; ++r) inner[pos++] = first[nb_[s]] + r;
      }
      for (int r = 0; r < 3; ++r) inner[pos++] = edof + r;
    }
  }
  for (int b = 0; b < 3; ++b) {
    outer[col++] = pos;
    for (int r = 0; r < n_dofs; ++r) inner[pos++] = r;
  }
  outer[col] = pos;
  std::fill(K.valuePtr(), K.valuePtr() + nnz, 0.0);
}

}  // namespace granpack
