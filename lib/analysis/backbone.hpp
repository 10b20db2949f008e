#pragma once
// Backbone (force-carrying network) and rattlers, by recursive elimination (paper section
// II.C; the method of paper I, recalled in section III.A).
//
// Rule:
//   1. A touching pair is force-carrying when its elastic normal force N exceeds
//      relative_threshold * <N>, <N> the mean over all touching pairs. Default 1e-4: an
//      equilibrium state is only known to eps_F P a^2 per force component (eps_F = 1e-4,
//      section III.A) and <N> = pi P a^2 / (z Phi) ~ P a^2 (eq. (7)), so a contact force
//      below ~1e-4 <N> cannot be told from zero.
//   2. A grain with fewer than k_min force-carrying contacts cannot be in equilibrium under
//      load: it is a rattler; its contacts are dropped, which may leave a neighbour below
//      k_min in turn. Repeat until nothing changes (done with a work list, O(n + contacts)).
//      k_min = 2 when mu > 0 (two contacts balance with friction when the forces lie along
//      the line joining the contact points, within the Coulomb cones), k_min = 4 when
//      mu = 0 (a frictionless sphere needs d + 1 = 4 normal forces not in one hemisphere;
//      three or fewer balance only in degenerate configurations).
// Then x0 = n_rattlers / n, z = 2 n_contacts / n, z* = z / (1 - x0) (section II.C), with
// n_contacts the force-carrying contacts between backbone grains.
#include <vector>

#include "contact/static_forces.hpp"
#include "model/option_fields.hpp"
#include "model/packing.hpp"

namespace granpack {

struct BackboneOptions {
  // A contact carries force when N > relative_threshold * <N> (<N> over all touching
  // pairs). 0 keeps every touching pair. Range [0, 1).
  double relative_threshold = 1e-4;
  // Minimum number of force-carrying contacts of a backbone grain, k_min. 0 chooses from
  // the friction coefficient: 2 when mu > 0, 4 when mu = 0. Range [0, 64].
  int min_contacts = 0;

  template <class Self, class Visit>
  static void for_each_field(Self& o, Visit&& visit) {
    visit(FieldInfo("force_threshold", "A contact carries force when N > this * <N> (backbone, z, "
                                       "z*, x0, Z(2), M1, M2; 0 keeps every touching pair)")
              .in(closed_open_range(0.0, 1.0)),
          o.relative_threshold);
    visit(FieldInfo("min_contacts", "k_min of the rattler rule: a backbone grain keeps at least "
                                    "this many force-carrying contacts (0: 2 with friction, 4 "
                                    "without)")
              .in(closed_range(0.0, 64.0)),
          o.min_contacts);
  }
  // Throws InputError naming the field, its value and the allowed range.
  void validate() const;
};

struct Backbone {
  std::vector<char> is_rattler;      // per grain: 1 when eliminated
  std::vector<char> contact_active;  // per ContactForces row: 1 when in the backbone
  int n_rattlers = 0;
  int n_contacts = 0;          // force-carrying contacts between backbone grains (N_c)
  int min_contacts = 0;        // k_min actually used
  double force_threshold = 0;  // absolute threshold on N actually used, N

  int size() const { return static_cast<int>(is_rattler.size()); }
  // x0 = n_rattlers / n (0 for an empty packing).
  double rattler_fraction() const;
  // z = 2 N_c / n, section II.C.
  double coordination() const;
  // z* = z / (1 - x0) = 2 N_c / (n - n_rattlers); 0 when every grain is a rattler.
  double backbone_coordination() const;
};

// k_min of the rule above for a friction coefficient mu.
int minimum_contacts(const BackboneOptions& options, double friction);

// The backbone of n_grains grains joined by the rows of `forces` (grain indices in
// [0, n_grains)); friction is the Coulomb coefficient mu, used only to choose k_min.
Backbone find_backbone(const ContactForces& forces, int n_grains, double friction,
                       const BackboneOptions& options = {});

// Same, with n and mu taken from the packing.
Backbone find_backbone(const Packing& packing, const ContactForces& forces,
                       const BackboneOptions& options = {});

}  // namespace granpack
