#pragma once
// Verlet pairs (R_i + R_j + skin) with the tangential history of each pair in flat arrays.
// A rebuild merges the old history into the new pair order (both sorted by (i, j)), so
// contact history survives every rebuild; load()/store() move it from/to a Packing.
#include <vector>

#include "contact/contact_store.hpp"
#include "contact/neighbor_list.hpp"
#include "model/packing.hpp"

namespace granpack {

class PairList {
 public:
  // New pair list at the packing's current positions; history of pairs kept when they
  // are in the new list (pairs that left the list have separated: history dropped).
  // new_of_old, when given, is the renumbering the packing has just undergone
  // (new_of_old[old grain] = new grain): the old history is relabelled before the merge.
  void rebuild(const Packing& packing, double skin, const std::vector<int>* new_of_old = nullptr);
  // Take the history from packing.contacts (call after rebuild).
  void load_history(const ContactStore& store);
  // Touching pairs (overlap > 0 at the last update) with their history.
  void store_history(ContactStore& store) const;

  std::size_t size() const { return i.size(); }

  std::vector<int> i, j;
  std::vector<Vec3> tangential_force;  // see ContactStore
  std::vector<Vec3> normal;
  std::vector<double> overlap;  // 0: not touching at the last update

 private:
  NeighborList search_;
  ContactStore old_;
};

}  // namespace granpack
