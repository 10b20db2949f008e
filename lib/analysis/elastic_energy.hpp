#pragma once
// Elastic energy stored in the contacts and its reduced forms (paper section III.B,
// eqs. (12)-(13)).
//
// Per contact, with the Hertz law N(h) (eq. (1)) and K_T = alpha_T K_N (eq. (2)):
//   normal       int_0^h N dh' = (2/5) N h                                   (J)
//   tangential   |T|^2 / (2 K_T),  K_T = alpha_T K_N(h)                        (J)
// W_el is their sum over every touching pair. This is the paper's
//   w = (1/n) sum_i sum_{j != i} [ 3^(2/3) N^(5/3) / (5 E~^(2/3) a^(1/3)) + |T|^2 / (4 K_T) ]
// (each contact appears twice in the double sum), which does count the tangential part.
// Reduced energy per grain, in E~ a^3 (a the mean diameter, n all grains):
//   w~ = W_el / (n E~ a^3).
// Force moment of eq. (13), over the force-carrying (backbone) contacts,
//   Z~(5/3) = < N^(5/3) (1 + 5 r_TN^2 / (6 alpha_T)) > / <N>^(5/3),  r_TN = |T| / N,
// with <N> the plain mean of N over the same contacts (the paper's brackets: "averages over
// all force-carrying contacts"; eq. (7) is used only to pass from <N> to P in eq. (12)).
// The tangential factor is exactly the ratio of the two energies above:
// |T|^2/(2 K_T) = (2/5) N h * 5 r_TN^2 / (6 alpha_T). Then eq. (12),
//   w~ = (3^(2/3) pi^(5/3) / 5) Z~(5/3) / (z^(2/3) Phi^(5/3) kappa^(5/2)),
// holds up to the O(h/a) of eq. (7) and the energy of contacts below the force threshold
// of the backbone (relative O(threshold^(5/3))).
#include "analysis/backbone.hpp"
#include "contact/static_forces.hpp"
#include "model/packing.hpp"

namespace granpack {

struct ElasticEnergy {
  double w_tilde = 0;         // W_el / (n E~ a^3)
  double Z53_tilde = 0;       // eq. (13), backbone contacts; 0 without contacts
  double W_el_joule = 0;      // W_normal + W_tangential, J
  double W_normal_joule = 0;  // sum (2/5) N h, J
  double W_tangential_joule = 0;  // sum |T|^2 / (2 K_T), J
  double Z53 = 0;             // <N^(5/3)> / <N>^(5/3) (no friction term)
};

// Over all rows of `forces` for the energies, over backbone.contact_active rows for the
// moments (backbone from the same `forces`). Throws InputError on mismatched sizes.
ElasticEnergy elastic_energy(const Packing& packing, const ContactForces& forces,
                             const Backbone& backbone);

// The two numbers the cycle table needs.
double w_tilde(const Packing& packing, const ContactForces& forces, const Backbone& backbone);
double Z53_tilde(const Packing& packing, const ContactForces& forces, const Backbone& backbone);

// Right-hand side of eq. (12): (3^(2/3) pi^(5/3) / 5) Z~(5/3) / (z^(2/3) Phi^(5/3) kappa^(5/2)).
double w_tilde_eq12(double Z53_tilde, double z, double phi, double kappa);

}  // namespace granpack
