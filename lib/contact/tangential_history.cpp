#include "contact/tangential_history.hpp"

#include "contact/hertz_mindlin.hpp"

namespace granpack {

TangentialHistory::TangentialHistory(const ContactStore& contacts) : contacts_(contacts) {
  index_.reserve(contacts.size());
  for (std::size_t c = 0; c < contacts.size(); ++c)
    index_.emplace(ContactStore::key(contacts.i[c], contacts.j[c]), c);
}

Vec3 TangentialHistory::rotated(int a, int b, const Vec3& n) const {
  const auto it = index_.find(ContactStore::key(a, b));
  if (it == index_.end() || !(contacts_.overlap[it->second] > 0.0)) return Vec3::Zero();
  return rotate_tangential(contacts_.tangential_force[it->second], contacts_.normal[it->second], n, 0.0);
}

}  // namespace granpack
