#pragma once
// Contact rows under a renumbering of the grains: the row (i, j) becomes (new[i], new[j]),
// swapped into i < j where the new numbers cross. A swapped row describes the same contact
// seen from the other grain: the force exerted by j on i is -T, the normal from j to i is
// -n, the overlap is the same.
#include <algorithm>
#include <numeric>
#include <vector>

#include "contact/contact_store.hpp"

namespace granpack {

// Rows relabelled by new_of_old (new_of_old[old grain] = new grain), then sorted by (i, j).
inline void renumber_contacts(ContactStore& c, const std::vector<int>& new_of_old) {
  ContactStore out;
  std::vector<std::size_t> order(c.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  auto key = [&](std::size_t k) {
    const int a = new_of_old[c.i[k]], b = new_of_old[c.j[k]];
    return ContactStore::key(std::min(a, b), std::max(a, b));
  };
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return key(x) < key(y); });
  for (std::size_t k : order) {
    const int a = new_of_old[c.i[k]], b = new_of_old[c.j[k]];
    const double sign = a < b ? 1.0 : -1.0;
    out.push_back(std::min(a, b), std::max(a, b), sign * c.tangential_force[k], sign * c.normal[k],
                  c.overlap[k]);
  }
  c = std::move(out);
}

}  // namespace granpack
