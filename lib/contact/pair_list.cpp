#include "contact/pair_list.hpp"
#include <algorithm>

#include "contact/contact_renumbering.hpp"

namespace granpack {

namespace {

// Copies history of the pairs of `from` (sorted) into the matching pairs of `to` (sorted).
template <class From, class To>
void merge_history(const From& from, To& to) {
  std::size_t a = 0;
  for (std::size_t b = 0; b < to.i.size() && a < from.i.size(); ++b) {
    const auto kb = ContactStore::key(to.i[b], to.j[b]);
    while (a < from.i.size() && ContactStore::key(from.i[a], from.j[a]) < kb) ++a;
    if (a < from.i.size() && ContactStore::key(from.i[a], from.j[a]) == kb) {
      to.tangential_force[b] = from.tangential_force[a];
      to.normal[b] = from.normal[a];
      to.overlap[b] = from.overlap[a];
    }
  }
}

}  // namespace

void PairList::rebuild(const Packing& p, double skin, const std::vector<int>* new_of_old) {
  old_.i.swap(i);
  old_.j.swap(j);
  old_.tangential_force.swap(tangential_force);
  old_.normal.swap(normal);
  old_.overlap.swap(overlap);
  if (new_of_old) renumber_contacts(old_, *new_of_old);
  search_.build(p.position, p.radius, p.cell, skin);
  i = search_.first();
  j = search_.second();
  tangential_force.assign(i.size(), Vec3::Zero());
  normal.assign(i.size(), Vec3::Zero());
  overlap.assign(i.size(), 0.0);
  merge_history(old_, *this);
}

void PairList::load_history(const ContactStore& store) {
  // The store may come unsorted from a file: sort a copy by key first.
  std::vector<std::size_t> order(store.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return ContactStore::key(store.i[x], store.j[x]) < ContactStore::key(store.i[y], store.j[y]);
  });
  ContactStore sorted;
  for (std::size_t k : order)
    sorted.push_back(store.i[k], store.j[k], store.tangential_force[k], store.normal[k],
                     store.overlap[k]);
  merge_history(sorted, *this);
}

void PairList::store_history(ContactStore& store) const {
  store.clear();
  for (std::size_t k = 0; k < size(); ++k)
    if (overlap[k] > 0.0) store.push_back(i[k], j[k], tangential_force[k], normal[k], overlap[k]);
}

}  // namespace granpack
