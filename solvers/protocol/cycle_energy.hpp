#pragma once
// Elastic energy of the contact network, for the w~ and Z~(5/3) columns of the pressure
// cycle table (paper section III.B, eqs. (12)-(13)).
//
// Stop-gap of the protocol layer: lib/analysis/elastic_energy.hpp (the analyses issue)
// will own these quantities; when it lands, the cycle table switches to it and this file
// goes.
//
//   W_el = sum over contacts [ (2/5) N h + |T|^2 / (2 K_T) ]                  J
//          (Hertz energy of eq. (1): integral of N dh = (2/5) N h; tangential elastic
//           energy with K_T = alpha_T K_N, eq. (2); the paper's double sum over i and
//           j != i counts each contact twice with half the weight: the same sum)
//   w~   = W_el / (n E~ a^3)                                                   eq. (12)
//   Z~(5/3) = < N^{5/3} (1 + 5 r_TN^2 / (6 alpha_T)) > / <N>^{5/3},  r_TN = |T|/N
//                                                                              eq. (13)
// with the averages over the backbone contacts, like Z(2) (analysis/force_statistics.hpp).
// For equal spheres and h << a, eq. (12) follows: w~ = 3^{2/3} pi^{5/3} Z~(5/3) /
// (5 z^{2/3} Phi^{5/3} kappa^{5/2}).
#include "analysis/backbone.hpp"
#include "contact/static_forces.hpp"
#include "model/packing.hpp"

namespace granpack {

struct ContactEnergy {
  double elastic_energy = 0.0;  // W_el, J, all touching pairs
  double w_tilde = 0.0;         // W_el / (n E~ a^3), a = mean diameter
  double Z53_tilde = 0.0;       // eq. (13); 0 without backbone contacts
};

// `forces` from compute_static_forces(packing), `backbone` from the same forces.
ContactEnergy contact_energy(const Packing& packing, const ContactForces& forces,
                             const Backbone& backbone);

}  // namespace granpack
