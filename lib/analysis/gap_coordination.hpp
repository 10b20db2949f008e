#pragma once
// Gap-dependent coordination numbers (paper section II.D and III.C, Figs. 8-9):
//   z(h) = mean number of neighbours of a grain separated by a gap |r_ij| - R_i - R_j <= h,
// averaged over all n grains (rattlers included), so that z(0) counts touching pairs:
//   z^I(h)   on the state as it is (z^I(0) ~ z when the equilibrium is accurate),
//   z^II(h)  after every rattler is pushed against the backbone in a random direction
//            (push_rattlers, analysis/rattler_push.hpp), so that it has three contacts.
// h in units of a (mean diameter), on the grid h_k = k h_step, 0 <= h_k <= h_max. A pair
// counts at h_k when gap <= (h_k + contact_tolerance) a: contacts made by push_rattlers
// are exact to round-off only. Rescaled interstice (Figs. 8-9):
//   h* = (Phi / Phi0)^(1/3) (a + h) - a   (h* = h when phi0 = 0).

#include <cstdint>
#include <vector>

#include "analysis/rattler_push.hpp"
#include "model/option_fields.hpp"
#include "model/packing.hpp"

namespace granpack {

struct GapCoordinationOptions {
  double h_max = 0.5;                // a. Range (0, 10].
  double h_step = 0.001;             // a. Range (0, h_max].
  double contact_tolerance = 1e-9;   // a. Range [0, 1e-3).
  double phi0 = 0.0;                 // Phi0 of h*; 0: h* = h. Range [0, 1).

  template <class Self, class Visit>
  static void for_each_field(Self& o, Visit&& visit) {
    visit(FieldInfo("zh_max", "Largest gap h of z(h), in a")
              .in(open_closed_range(0.0, 10.0)).grouped(kDistributions),
          o.h_max);
    visit(FieldInfo("zh_step", "Grid step of z(h), in a (at most --zh-max)")
              .in(above(0.0)).grouped(kDistributions),
          o.h_step);
    visit(FieldInfo("zh_contact_tolerance", "Gaps below this count as contacts, in a")
              .in(closed_open_range(0.0, 1e-3)).programmatic(),
          o.contact_tolerance);
    visit(FieldInfo("zh_phi0", "Phi0 of h* (0: h* = h)").in(closed_open_range(0.0, 1.0)).programmatic(),
          o.phi0);
  }
  void validate() const;
};

struct GapCoordination {
  std::vector<double> h;       // a
  std::vector<double> h_star;  // (Phi/Phi0)^(1/3) (a + h) - a, in a
  std::vector<double> z;       // z(h_k)
};

// z(h) of the packing as it is (z^I on a relaxed state, z^II on a pushed one). Cell-list
// search, O(n). Throws InputError on invalid options or an empty packing.
GapCoordination gap_coordination(const Packing& packing, const GapCoordinationOptions& options = {});

}  // namespace granpack
