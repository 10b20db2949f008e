#pragma once
// Pairs of grains closer than R_i + R_j + skin, found with a cell list in the periodic box
// (minimum image). Pairs come sorted by (i, j), i < j, so contact history can be carried
// across rebuilds by a merge.
#include <vector>

#include "model/cell.hpp"
#include "model/vec.hpp"

namespace granpack {

class NeighborList {
 public:
  // Rebuilds the list. Positions need not be folded into the cell. skin >= 0, m.
  void build(const std::vector<Vec3>& position, const std::vector<double>& radius,
             const Cell& cell, double skin);

  std::size_t size() const { return first_.size(); }
  const std::vector<int>& first() const { return first_; }
  const std::vector<int>& second() const { return second_; }

 private:
  std::vector<int> first_, second_;
  std::vector<int> bin_head_, bin_next_;  // reused between builds: no allocation once sized
  std::vector<std::pair<int, int>> scratch_;
};

}  // namespace granpack
