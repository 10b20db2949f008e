#include "analysis/force_statistics.hpp"

#include <string>

#include "model/errors.hpp"

namespace granpack {

ForceStatistics force_statistics(const ContactForces& f, const Backbone& b) {
  if (b.contact_active.size() != f.size())
    throw InputError("force_statistics: backbone has " + std::to_string(b.contact_active.size()) +
                     " contact flags for " + std::to_string(f.size()) + " contacts");
  ForceStatistics s;
  double sum = 0.0, sum2 = 0.0;
  for (std::size_t c = 0; c < f.size(); ++c) {
    if (!b.contact_active[c]) continue;
    const double n = f.normal_force[c];
    ++s.n_contacts;
    sum += n;
    sum2 += n * n;
  }
  if (s.n_contacts == 0) return s;
  s.mean_normal = sum / s.n_contacts;
  s.Z2 = (sum2 / s.n_contacts) / (s.mean_normal * s.mean_normal);  // eq. (11)

  // Friction mobilisation |T|/N, split at <N> (section II.D). Active contacts have N > 0.
  double m_strong = 0.0, m_weak = 0.0;
  for (std::size_t c = 0; c < f.size(); ++c) {
    if (!b.contact_active[c]) continue;
    const double n = f.normal_force[c];
    const double mobilisation = f.tangential[c].norm() / n;
    if (n > s.mean_normal) {
      ++s.n_strong;
      m_strong += mobilisation;
    } else if (n < s.mean_normal) {
      ++s.n_weak;
      m_weak += mobilisation;
    }
  }
  if (s.n_strong > 0) s.M1 = m_strong / s.n_strong;
  if (s.n_weak > 0) s.M2 = m_weak / s.n_weak;
  return s;
}

}  // namespace granpack
