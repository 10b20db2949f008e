#include "analysis/contact_stress.hpp"

#include <algorithm>
#include <cmath>

#include "model/errors.hpp"

namespace granpack {

ContactStressPeak contact_stress_peak(const Packing& p, const ContactForces& forces) {
  const double modulus = p.material.effective_modulus();  // E~, Pa
  ContactStressPeak peak;
  for (std::size_t c = 0; c < forces.size(); ++c) {
    const double ri = p.radius[forces.i[c]], rj = p.radius[forces.j[c]];
    const double eff_radius = ri * rj / (ri + rj);  // R*, m
    const double n = std::max(0.0, forces.normal_force[c]);
    const double p_max =
        std::cbrt(3.0 * n * modulus * modulus / (2.0 * M_PI * M_PI * M_PI * eff_radius * eff_radius));
    if (p_max > peak.p_max) {
      peak.p_max = p_max;
      peak.tau_max = kShearToContactPressure * p_max;
      peak.i = forces.i[c];
      peak.j = forces.j[c];
    }
    const double ratio = forces.overlap[c] / (ri + rj);
    if (ratio > peak.overlap_ratio) {
      peak.overlap_ratio = ratio;
      peak.overlap_i = forces.i[c];
      peak.overlap_j = forces.j[c];
    }
  }
  return peak;
}

std::string overlap_warning(const ContactStressPeak& peak) {
  if (!(peak.overlap_ratio > kMaxOverlapRatio)) return {};
  return "grains " + std::to_string(peak.overlap_i) + " and " + std::to_string(peak.overlap_j) +
         " overlap by h/a = " + format_number(peak.overlap_ratio, 3) +
         ", past the small-strain bound " + format_number(kMaxOverlapRatio) +
         " of the Hertz law: the elastic model does not describe this state";
}

std::string elastic_limit_warning(const Packing& p, const ContactStressPeak& peak) {
  const double limit = p.material.max_shear_stress;
  if (!(peak.tau_max > limit)) return {};
  return "the largest shear stress in the grains, tau_max = " + format_number(peak.tau_max, 3) +
         " Pa at the contact of grains " + std::to_string(peak.i) + " and " +
         std::to_string(peak.j) + " (p_max = " + format_number(peak.p_max, 3) +
         " Pa, eqs. 8-9), passes the material's elastic limit " + format_number(limit, 3) +
         " Pa: real grains would break or yield there (the elastic model goes on regardless; "
         "--elastic-limit sets the limit)";
}

}  // namespace granpack
