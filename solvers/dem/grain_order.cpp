#include "dem/grain_order.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "contact/contact_renumbering.hpp"

namespace granpack {

namespace {

// The 10 low bits of v spread to every third bit (bit b to bit 3b).
std::uint32_t spread_bits(std::uint32_t v) {
  v &= 0x3ffu;
  v = (v | (v << 16)) & 0x030000ffu;
  v = (v | (v << 8)) & 0x0300f00fu;
  v = (v | (v << 4)) & 0x030c30c3u;
  v = (v | (v << 2)) & 0x09249249u;
  return v;
}

}  // namespace

std::vector<int> morton_order(const std::vector<Vec3>& position, const Cell& cell) {
  constexpr int kSlabs = 1 << 10;
  const int n = static_cast<int>(position.size());
  // Code in the high 32 bits, the old index in the low ones: a sort of the keys is the
  // stable sort of the codes.
  std::vector<std::uint64_t> key(n);
  for (int k = 0; k < n; ++k) {
    std::uint32_t code = 0;
    for (int a = 0; a < 3; ++a) {
      double s = position[k][a] / cell.length[a];
      s -= std::floor(s);
      const auto slab = static_cast<std::uint32_t>(std::clamp(static_cast<int>(s * kSlabs), 0, kSlabs - 1));
      code |= spread_bits(slab) << a;
    }
    key[k] = (static_cast<std::uint64_t>(code) << 32) | static_cast<std::uint32_t>(k);
  }
  std::sort(key.begin(), key.end());
  std::vector<int> old_of_new(n);
  for (int k = 0; k < n; ++k) old_of_new[k] = static_cast<int>(key[k] & 0xffffffffu);
  return old_of_new;
}

std::vector<int> inverse_permutation(const std::vector<int>& p) {
  std::vector<int> q(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) q[p[k]] = static_cast<int>(k);
  return q;
}

void renumber_grains(Packing& p, const std::vector<int>& old_of_new) {
  permute(p.position, old_of_new);
  permute(p.position_fine, old_of_new);
  permute(p.velocity, old_of_new);
  permute(p.angular_velocity, old_of_new);
  permute(p.radius, old_of_new);
  renumber_contacts(p.contacts, inverse_permutation(old_of_new));
}

}  // namespace granpack
