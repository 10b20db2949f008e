#pragma once
// Pair correlation function g(r) of the grain centres (paper section III.C, Fig. 7), with
// the minimum-image convention, and its rescaled abscissa r* = r (Phi / Phi0)^(1/3) under
// which curves at different pressures superpose (Phi0: the initial low-pressure solid
// fraction of the series).
//
// Distances are in units of a, the mean diameter. Bin k covers [k dr, (k+1) dr) and
//   g_k = count_k / [ n (n - 1) / 2 * V_k / Omega ],  V_k = (4 pi / 3) (r_hi^3 - r_lo^3),
// count_k the number of unordered pairs with centre distance in the bin: the ratio to the
// pair count of an ideal gas (uniform, independent centres) at the same density, so
// g -> 1 at large r. V_k is the exact shell volume (4 pi r^2 dr + pi dr^3 / 3).
// cumulative_k = 2 (pairs closer than r_hi) / n: the mean number of centres within r_hi of
// a centre (12 just past the first shell of an FCC crystal).
#include <vector>

#include "model/option_fields.hpp"
#include "model/packing.hpp"

namespace granpack {

struct PairCorrelationOptions {
  double r_max = 3.0;       // in units of a; must be < half the shortest cell length
  double bin_width = 0.01;  // dr, in units of a. Range (0, r_max].
  double phi0 = 0.0;        // Phi0 of the rescaling; 0: r* = r. Range [0, 1).

  template <class Self, class Visit>
  static void for_each_field(Self& o, Visit&& visit) {
    visit(FieldInfo("gr_rmax", "Largest r of g(r), in a (must be < half the shortest cell length)")
              .in(open_range(0.0, 1e3)).grouped(kDistributions),
          o.r_max);
    visit(FieldInfo("gr_dr", "Bin width of g(r), in a (at most --gr-rmax)")
              .in(above(0.0)).grouped(kDistributions),
          o.bin_width);
    visit(FieldInfo("gr_phi0", "Phi0 of r* (0: r* = r)").in(closed_open_range(0.0, 1.0)).programmatic(),
          o.phi0);
  }
  void validate() const;
};

struct PairCorrelationBin {
  double r = 0;           // bin centre, a
  double r_star = 0;      // r (Phi / Phi0)^(1/3), a
  double g = 0;
  long count = 0;         // pairs in the bin
  double cumulative = 0;  // mean number of neighbours closer than the bin's upper edge
};

struct PairCorrelation {
  double diameter = 0;  // a, m
  double phi = 0;       // Phi of the state
  double scale = 1;     // (Phi / Phi0)^(1/3) (1 when phi0 = 0)
  std::vector<PairCorrelationBin> bins;
};

// Cell-list search (contact/neighbor_list.hpp), O(n) for a fixed r_max. Throws InputError
// on invalid options, fewer than 2 grains, or r_max >= L_min / 2 (the minimum image
// would miss pairs).
PairCorrelation pair_correlation(const Packing& packing, const PairCorrelationOptions& options = {});

}  // namespace granpack
