#pragma once
// Contacts as rows (i, j) with i < j and a flat history block (STYLE.md 4).
//
// With the minimum-image convention a pair touches through one periodic image only (cell
// lengths > 2 diameters are required), so (i, j) identifies a contact. The history is what
// the incremental tangential law needs from one step to the next:
//   tangential_force  T, N, force exerted by i on j, in the tangent plane of `normal`;
//   normal            unit vector from i to j when T was last updated;
//   overlap           elastic normal deflection h, m, when T was last updated (K_T ~ h^1/2
//                     is recovered from it to scale T down on unloading).
#include <cstdint>
#include <vector>

#include "model/vec.hpp"

namespace granpack {

struct ContactStore {
  std::vector<int> i, j;
  std::vector<Vec3> tangential_force;
  std::vector<Vec3> normal;
  std::vector<double> overlap;

  std::size_t size() const { return i.size(); }
  void clear() {
    i.clear();
    j.clear();
    tangential_force.clear();
    normal.clear();
    overlap.clear();
  }
  void push_back(int a, int b, const Vec3& t, const Vec3& n, double h) {
    i.push_back(a);
    j.push_back(b);
    tangential_force.push_back(t);
    normal.push_back(n);
    overlap.push_back(h);
  }
  static std::uint64_t key(int a, int b) {
    return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
  }
};

}  // namespace granpack
