#pragma once
// Fixed sparsity pattern of the network stiffness K~ (network_model.hpp), so that each
// Newton iteration writes the contact blocks straight into the compressed matrix instead
// of building a triplet list and sorting it (2.7 million triplets and three fresh
// matrices per evaluation at n = 4000, mu = 0.3: 43 ms, and 0.5 s the first time, most of
// it page faults on fresh memory; the pattern costs ~the same once, and is rebuilt only
// when a contact opens or closes or the unknowns change).
//
// Unknowns of a grain k form one contiguous range [first[k], first[k] + size[k]) (y_k,
// then theta_k; size 0, 3 or 6), ranges in increasing k, the three cell strains last.
// Pattern: for each grain column, the dense blocks of the grain itself and of every
// grain it touches (rows in grain order), then the three cell rows; the cell columns are
// dense. The same pattern for a symmetric and an unsymmetric K (blocks are dense 3x3 or
// 6x6 either way), so the symbolic analysis of CHOLMOD / UMFPACK is reused as long as the
// contact set holds.
#include <Eigen/Sparse>
#include <array>
#include <vector>

namespace granpack {

class StiffnessPattern {
 public:
  // first, size: per grain (see above); n_dofs: all unknowns incl. the 3 cell strains.
  // pairs_i, pairs_j, touching: the candidate pairs; only touching pairs between grains
  // that both have unknowns couple two grains. Sets K's structure (values zeroed).
  void build(const std::vector<int>& first, const std::vector<int>& size, int n_dofs,
             const std::vector<int>& pairs_i, const std::vector<int>& pairs_j,
             const std::vector<char>& touching, Eigen::SparseMatrix<double>& K);

  // Offsets of grain h's rows in the columns of grain g, for candidate pair c = (i, j):
  // [0] (i in i), [1] (j in i), [2] (i in j), [3] (j in j); -1 where not coupled.
  const std::array<int, 4>& pair_offsets(std::size_t c) const { return pair_off_[c]; }
  // Row offset of the cell rows in the columns of grain g.
  int cell_row_offset(int g) const { return cell_off_[g]; }
  // The touching flags the pattern was built for.
  const std::vector<char>& touching() const { return touching_; }

 private:
  std::vector<int> nb_start_, nb_;  // per grain: sorted coupled grains (incl. itself), CSR
  std::vector<int> nb_off_;         // row offset of nb_[q] in the columns of its grain
  std::vector<int> cell_off_;       // per grain
  std::vector<std::array<int, 4>> pair_off_;
  std::vector<char> touching_;
};

}  // namespace granpack
