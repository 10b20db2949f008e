#include "analysis/pair_correlation.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "contact/neighbor_list.hpp"
#include "model/errors.hpp"

namespace granpack {

void PairCorrelationOptions::validate() const {
  check_fields(*this, "PairCorrelationOptions");
  require_range("PairCorrelationOptions::gr_dr", bin_width, 0.0, r_max * (1.0 + 1e-12), false);
  if (r_max / bin_width > 1e7)
    throw InputError("pair_correlation: r_max / bin_width = " + std::to_string(r_max / bin_width) +
                     ": must be <= 1e7 bins");
}

PairCorrelation pair_correlation(const Packing& p, const PairCorrelationOptions& options) {
  options.validate();
  const int n = p.size();
  if (n < 2) throw InputError("pair_correlation: " + std::to_string(n) + " grains: need at least 2");
  PairCorrelation out;
  out.diameter = p.mean_diameter();
  out.phi = p.solid_fraction();
  out.scale = options.phi0 > 0.0 ? std::cbrt(out.phi / options.phi0) : 1.0;
  const double a = out.diameter;
  const double r_cut = options.r_max * a;  // m
  const double half_box = 0.5 * p.cell.length.minCoeff();
  if (!(r_cut < half_box))
    throw InputError("pair_correlation.r_max = " + std::to_string(options.r_max) +
                     " a: must be < half the shortest cell length (" +
                     std::to_string(half_box / a) + " a)");

  const int n_bins = static_cast<int>(std::ceil(options.r_max / options.bin_width - 1e-9));
  out.bins.resize(n_bins);
  const double dr = options.bin_width;

  // Every pair closer than r_cut is listed when R_i + R_j + skin >= r_cut for all pairs.
  const double r_min = *std::min_element(p.radius.begin(), p.radius.end());
  NeighborList list;
  list.build(p.position, p.radius, p.cell, std::max(0.0, r_cut - 2.0 * r_min));
  for (std::size_t k = 0; k < list.size(); ++k) {
    const Vec3 r = p.cell.minimum_image(p.position[list.second()[k]] - p.position[list.first()[k]]);
    const double d = r.norm() / a;
    if (!(d < options.r_max)) continue;
    const int b = std::min(n_bins - 1, static_cast<int>(d / dr));
    ++out.bins[b].count;
  }

  // Ideal-gas pair count in a shell: n (n - 1) / 2 * V_k / Omega, lengths in a.
  const double omega = p.cell.volume() / (a * a * a);
  const double pairs = 0.5 * n * (n - 1.0);
  long below = 0;
  for (int b = 0; b < n_bins; ++b) {
    PairCorrelationBin& bin = out.bins[b];
    const double lo = b * dr, hi = std::min(options.r_max, (b + 1) * dr);
    bin.r = 0.5 * (lo + hi);
    bin.r_star = bin.r * out.scale;
    const double shell = (4.0 * M_PI / 3.0) * (hi * hi * hi - lo * lo * lo);
    bin.g = bin.count / (pairs * shell / omega);
    below += bin.count;
    bin.cumulative = 2.0 * below / n;
  }
  return out;
}

}  // namespace granpack
