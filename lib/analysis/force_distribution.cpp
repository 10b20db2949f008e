#include "analysis/force_distribution.hpp"

#include <cmath>
#include <string>

#include "model/errors.hpp"

namespace granpack {

void ForceDistributionOptions::validate() const {
  check_fields(*this, "ForceDistributionOptions");
  require_range("ForceDistributionOptions::pf_bin", bin_width, 0.0, f_max * (1.0 + 1e-12), false);
  if (f_max / bin_width > 1e6)
    throw InputError("force_distribution: f_max / bin_width = " + std::to_string(f_max / bin_width) +
                     ": must be <= 1e6 bins");
}

ForceDistribution force_distribution(const ContactForces& f, const Backbone& b,
                                     const ForceDistributionOptions& options) {
  options.validate();
  if (b.contact_active.size() != f.size())
    throw InputError("force_distribution: backbone has " + std::to_string(b.contact_active.size()) +
                     " contact flags for " + std::to_string(f.size()) + " contacts");
  const double w = options.bin_width;
  const int last = static_cast<int>(std::lround(options.f_max / w));
  ForceDistribution out;
  out.bins.resize(last + 1);
  for (int k = 0; k <= last; ++k) {
    out.bins[k].f_center = k * w;
    out.bins[k].width = k == 0 ? 0.5 * w : w;
  }

  double sum = 0.0;
  for (std::size_t c = 0; c < f.size(); ++c) {
    if (!b.contact_active[c]) continue;
    ++out.n_contacts;
    sum += f.normal_force[c];
  }
  if (out.n_contacts == 0) return out;
  out.mean_normal = sum / out.n_contacts;

  for (std::size_t c = 0; c < f.size(); ++c) {
    if (!b.contact_active[c]) continue;
    const double fr = f.normal_force[c] / out.mean_normal;  // f = N / <N>
    const double k = std::floor(fr / w + 0.5);              // nearest centre
    if (k > last) {
      ++out.n_beyond;
      continue;
    }
    ++out.bins[static_cast<int>(k)].count;
  }
  for (ForceHistogramBin& bin : out.bins)
    bin.density = bin.count / (out.n_contacts * bin.width);
  return out;
}

ForceDistribution force_distribution(const Packing& packing, const ContactForces& forces,
                                     const ForceDistributionOptions& options,
                                     const BackboneOptions& backbone_options) {
  return force_distribution(forces, find_backbone(packing, forces, backbone_options), options);
}

}  // namespace granpack
