#pragma once
// The tangential forces stored with a state (packing.contacts), looked up by pair and
// carried onto the pair's current normal: the one rule by which `analyze`
// (static_forces.cpp) and Newton's increments (network_model.cpp) read a state's friction
// history, so both see the same forces.
#include <cstdint>
#include <unordered_map>

#include "contact/contact_store.hpp"
#include "model/vec.hpp"

namespace granpack {

class TangentialHistory {
 public:
  // Keeps a reference: `contacts` must outlive this object and stay unchanged.
  explicit TangentialHistory(const ContactStore& contacts);
  // The stored T of pair (a, b), N, rotated from its stored normal onto n (rigid rotation,
  // rotate_tangential with no twist); zero if the pair has no stored contact or its
  // stored overlap is not positive.
  Vec3 rotated(int a, int b, const Vec3& n) const;

 private:
  const ContactStore& contacts_;
  std::unordered_map<std::uint64_t, std::size_t> index_;
};

}  // namespace granpack
