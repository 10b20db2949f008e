#pragma once
// Normal force distribution and friction mobilisation over the force-carrying (backbone)
// contacts (paper section II.D, Table I):
//   <N>                  mean normal force, N
//   Z(2) = <N^2>/<N>^2   width of the normal force distribution, eq. (11)
//   M1 = mean |T|/N over contacts with N > <N>   (strong contacts)
//   M2 = mean |T|/N over contacts with N < <N>   (weak contacts)
// An average over an empty set is reported as 0 (no contacts: <N> = Z(2) = 0; a uniform
// force network, where no N differs from <N>, gives M1 = M2 = 0).
#include "analysis/backbone.hpp"
#include "contact/static_forces.hpp"

namespace granpack {

struct ForceStatistics {
  int n_contacts = 0;      // contacts averaged over
  int n_strong = 0;        // of which N > <N>
  int n_weak = 0;          // of which N < <N>
  double mean_normal = 0;  // <N>, N
  double Z2 = 0;           // <N^2> / <N>^2, eq. (11)
  double M1 = 0;           // <|T|/N> over N > <N>
  double M2 = 0;           // <|T|/N> over N < <N>
};

// Over the rows of `forces` with backbone.contact_active set (backbone from the same
// `forces`).
ForceStatistics force_statistics(const ContactForces& forces, const Backbone& backbone);

}  // namespace granpack
