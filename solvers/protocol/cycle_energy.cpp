#include "protocol/cycle_energy.hpp"

#include <cmath>

#include "contact/hertz_mindlin.hpp"

namespace granpack {

ContactEnergy contact_energy(const Packing& packing, const ContactForces& forces,
                             const Backbone& backbone) {
  ContactEnergy e;
  const Material& mat = packing.material;
  const double modulus = mat.effective_modulus();
  const double alpha_t = mat.tangential_ratio();
  double sum_n = 0.0, sum_n53 = 0.0;
  long count = 0;
  for (std::size_t c = 0; c < forces.size(); ++c) {
    const double N = forces.normal_force[c], h = forces.overlap[c];
    const double ri = packing.radius[forces.i[c]], rj = packing.radius[forces.j[c]];
    const double kn = hertz_normal_stiffness(modulus, ri * rj / (ri + rj), h);
    const double t2 = forces.tangential[c].squaredNorm();
    e.elastic_energy += 0.4 * N * h;                          // (2/5) N h, eq. (1)
    if (kn > 0.0) e.elastic_energy += t2 / (2.0 * alpha_t * kn);  // |T|^2 / (2 K_T)
    if (c < backbone.contact_active.size() && backbone.contact_active[c] && N > 0.0) {
      const double r2 = t2 / (N * N);
      sum_n += N;
      sum_n53 += std::pow(N, 5.0 / 3.0) * (1.0 + 5.0 * r2 / (6.0 * alpha_t));
      ++count;
    }
  }
  const int n = packing.size();
  const double a = packing.mean_diameter();
  if (n > 0) e.w_tilde = e.elastic_energy / (n * modulus * a * a * a);
  if (count > 0) {
    const double mean_n = sum_n / count;
    e.Z53_tilde = (sum_n53 / count) / std::pow(mean_n, 5.0 / 3.0);
  }
  return e;
}

}  // namespace granpack
