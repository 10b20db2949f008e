#include "analysis/gap_coordination.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "contact/neighbor_list.hpp"
#include "model/errors.hpp"

namespace granpack {

void GapCoordinationOptions::validate() const {
  check_fields(*this, "GapCoordinationOptions");
  require_range("GapCoordinationOptions::zh_step", h_step, 0.0, h_max * (1.0 + 1e-12), false);
  if (h_max / h_step > 1e7)
    throw InputError("gap_coordination: h_max / h_step = " + std::to_string(h_max / h_step) +
                     ": must be <= 1e7 grid points");
}

GapCoordination gap_coordination(const Packing& p, const GapCoordinationOptions& options) {
  options.validate();
  const int n = p.size();
  if (n < 1) throw InputError("gap_coordination: empty packing");
  const double a = p.mean_diameter();
  const int last = static_cast<int>(std::floor(options.h_max / options.h_step + 1e-9));
  GapCoordination out;
  out.h.resize(last + 1);
  out.h_star.resize(last + 1);
  out.z.assign(last + 1, 0.0);
  const double scale = options.phi0 > 0.0 ? std::cbrt(p.solid_fraction() / options.phi0) : 1.0;
  for (int k = 0; k <= last; ++k) {
    out.h[k] = k * options.h_step;
    out.h_star[k] = scale * (1.0 + out.h[k]) - 1.0;
  }

  // Pairs with gap < skin are listed (cut = R_i + R_j + skin).
  NeighborList list;
  list.build(p.position, p.radius, p.cell, (options.h_max + options.contact_tolerance) * a * 1.000001);
  std::vector<long> first_level(last + 2, 0);  // pairs whose smallest admitted grid level is k
  for (std::size_t c = 0; c < list.size(); ++c) {
    const int i = list.first()[c], j = list.second()[c];
    const double gap =
        (p.cell.minimum_image(p.position[j] - p.position[i]).norm() - p.radius[i] - p.radius[j]) / a -
        options.contact_tolerance;
    // Counted at h_k when gap <= h_k: first level ceil(gap / h_step).
    const double level = gap <= 0.0 ? 0.0 : std::ceil(gap / options.h_step);
    if (level > last) continue;
    int k = static_cast<int>(level);
    if (k > 0 && gap <= out.h[k - 1]) --k;  // ceil round-off at grid points
    ++first_level[k];
  }
  long cumulative = 0;
  for (int k = 0; k <= last; ++k) {
    cumulative += first_level[k];
    out.z[k] = 2.0 * cumulative / n;
  }
  return out;
}

}  // namespace granpack
