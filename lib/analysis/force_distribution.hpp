#pragma once
// Normalised normal force distribution P(f), f = N / <N> (paper section III.B, Fig. 5),
// over the force-carrying contacts (the backbone of analysis/backbone.hpp).
//
// Bins are centred on multiples of the bin width w, so that f = 1 (a uniform network)
// falls in the middle of a bin: bin k (k = 0 .. K, K = round(f_max / w)) collects
// (k - 1/2) w <= f < (k + 1/2) w, except bin 0, which is [0, w/2) (width w/2).
// density_k = count_k / (n_contacts * width_k): a probability density in f, so that
// sum_k density_k width_k = 1 - (fraction of contacts with f >= (K + 1/2) w).
#include <vector>

#include "analysis/backbone.hpp"
#include "contact/static_forces.hpp"
#include "model/option_fields.hpp"
#include "model/packing.hpp"

namespace granpack {

struct ForceDistributionOptions {
  double bin_width = 0.1;  // w, in units of <N>. Range (0, f_max].
  double f_max = 6.0;      // centre of the last bin, in units of <N>. Range (0, 1e4).
  // Throws InputError naming the field, its value and the allowed range.

  template <class Self, class Visit>
  static void for_each_field(Self& o, Visit&& visit) {
    visit(FieldInfo("pf_bin", "Bin width of P(f), in <N> (at most --pf-max)")
              .in(above(0.0)).grouped(kDistributions),
          o.bin_width);
    visit(FieldInfo("pf_max", "Centre of the last P(f) bin, in <N>")
              .in(open_range(0.0, 1e4)).grouped(kDistributions),
          o.f_max);
  }
  void validate() const;
};

struct ForceHistogramBin {
  double f_center = 0;  // k w
  double width = 0;     // w (w/2 for bin 0)
  double density = 0;   // count / (n_contacts width), 1/<N>
  int count = 0;
};

struct ForceDistribution {
  int n_contacts = 0;      // force-carrying contacts counted (denominator of the density)
  int n_beyond = 0;        // of which f >= upper edge of the last bin (in no bin)
  double mean_normal = 0;  // <N> over the force-carrying contacts, N
  std::vector<ForceHistogramBin> bins;
};

// Over the rows of `forces` with backbone.contact_active set. No contact: empty counts,
// mean_normal = 0, every density 0.
ForceDistribution force_distribution(const ContactForces& forces, const Backbone& backbone,
                                     const ForceDistributionOptions& options = {});

// Same, with the backbone found by find_backbone(packing, forces, backbone_options).
ForceDistribution force_distribution(const Packing& packing, const ContactForces& forces,
                                     const ForceDistributionOptions& options = {},
                                     const BackboneOptions& backbone_options = {});

}  // namespace granpack
