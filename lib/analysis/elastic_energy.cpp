#include "analysis/elastic_energy.hpp"

#include <cmath>
#include <string>

#include "contact/hertz_mindlin.hpp"
#include "model/errors.hpp"

namespace granpack {

ElasticEnergy elastic_energy(const Packing& p, const ContactForces& f, const Backbone& b) {
  if (b.contact_active.size() != f.size())
    throw InputError("elastic_energy: backbone has " + std::to_string(b.contact_active.size()) +
                     " contact flags for " + std::to_string(f.size()) + " contacts");
  ElasticEnergy e;
  const double modulus = p.material.effective_modulus();
  const double alpha_t = p.material.tangential_ratio();
  double sum_n = 0.0, sum_53 = 0.0, sum_53_tilde = 0.0;
  int count = 0;
  for (std::size_t c = 0; c < f.size(); ++c) {
    const double N = f.normal_force[c], h = f.overlap[c];
    if (!(h > 0.0)) continue;
    e.W_normal_joule += 0.4 * N * h;  // int_0^h N dh' for N ~ h^(3/2)
    const double t2 = f.tangential[c].squaredNorm();
    if (t2 > 0.0) {
      const int i = f.i[c], j = f.j[c];
      const double rstar = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
      const double kt = alpha_t * hertz_normal_stiffness(modulus, rstar, h);
      e.W_tangential_joule += t2 / (2.0 * kt);
    }
    if (!b.contact_active[c]) continue;
    ++count;
    const double n53 = std::pow(N, 5.0 / 3.0);
    const double r_tn2 = t2 / (N * N);  // (|T| / N)^2; active contacts have N > 0
    sum_n += N;
    sum_53 += n53;
    sum_53_tilde += n53 * (1.0 + 5.0 * r_tn2 / (6.0 * alpha_t));  // eq. (13)
  }
  e.W_el_joule = e.W_normal_joule + e.W_tangential_joule;
  const double a = p.mean_diameter();
  if (p.size() > 0 && a > 0.0) e.w_tilde = e.W_el_joule / (p.size() * modulus * a * a * a);
  if (count > 0 && sum_n > 0.0) {
    const double mean53 = std::pow(sum_n / count, 5.0 / 3.0);
    e.Z53 = (sum_53 / count) / mean53;
    e.Z53_tilde = (sum_53_tilde / count) / mean53;
  }
  return e;
}

double w_tilde(const Packing& p, const ContactForces& f, const Backbone& b) {
  return elastic_energy(p, f, b).w_tilde;
}

double Z53_tilde(const Packing& p, const ContactForces& f, const Backbone& b) {
  return elastic_energy(p, f, b).Z53_tilde;
}

double w_tilde_eq12(double Z53_tilde, double z, double phi, double kappa) {
  return std::pow(3.0, 2.0 / 3.0) * std::pow(M_PI, 5.0 / 3.0) / 5.0 * Z53_tilde /
         (std::pow(z, 2.0 / 3.0) * std::pow(phi, 5.0 / 3.0) * std::pow(kappa, 2.5));
}

}  // namespace granpack
