#include "common/runaway_guard.hpp"

#include <algorithm>
#include <cmath>

#include "model/errors.hpp"

namespace granpack {
namespace {

// Whether every component of `v` is finite, in one vectorised sum: x * 0 is 0 for a
// finite x and NaN for an infinite or NaN one, and a NaN survives any sum (in any order).
bool all_finite(const std::vector<Vec3>& v) {
  const Eigen::Map<const Eigen::ArrayXd> a(v.empty() ? nullptr : v[0].data(),
                                           static_cast<Eigen::Index>(3 * v.size()));
  return (a * 0.0).sum() == 0.0;
}

// The first grain with a non-finite position, velocity or spin, or "" (also for the cell).
// The grains are searched, and the message built, only when a sum above says one is
// there: the DEM asks at every check, and a string per grain there was 4 % of its step
// (callgrind, n = 200).
std::string non_finite_quantity(const Packing& p) {
  if (!p.cell.length.allFinite()) return "non-finite cell length";
  if (!p.cell.strain_rate.allFinite()) return "non-finite cell strain rate";
  if (all_finite(p.position) && all_finite(p.velocity) && all_finite(p.angular_velocity))
    return {};
  for (int k = 0; k < p.size(); ++k) {
    const char* what = !p.position[k].allFinite()           ? "position"
                       : !p.velocity[k].allFinite()         ? "velocity"
                       : !p.angular_velocity[k].allFinite() ? "angular velocity"
                                                            : nullptr;
    if (what) return "grain " + std::to_string(k) + ": non-finite " + what;
  }
  return {};
}

struct WorstOverlap {
  double ratio = -INFINITY;  // h / (R_i + R_j)
  int i = -1, j = -1;
};

// The most overlapping pair (brute force over pairs: called only when the stiffness bound
// below says a contact may be past the small-strain bound).
WorstOverlap worst_overlap(const Packing& p) {
  WorstOverlap w;
  for (int i = 0; i < p.size(); ++i)
    for (int j = i + 1; j < p.size(); ++j) {
      Vec3 r;
      const double h = p.overlap(i, j, r) / (p.radius[i] + p.radius[j]);
      if (h > w.ratio) w = {h, i, j};
    }
  return w;
}

// The largest overlap over the mean diameter that a contact of stiffness K_N can have:
// K_N = E~ sqrt(R* h) (contact/hertz_mindlin.hpp) gives h = K_N^2 / (E~^2 R*), largest for
// the smallest R* (half the smallest radius).
double overlap_ratio_bound(const Packing& p, double k_normal) {
  double rmin = INFINITY;
  for (double r : p.radius) rmin = std::min(rmin, r);
  const double modulus = p.material.effective_modulus();
  return k_normal * k_normal / (modulus * modulus * 0.5 * rmin) / p.mean_diameter();
}

std::string out_of_scale_load(const EquilibriumReport& r, double bound) {
  const auto limit = [bound] { return " (bound " + format_number(bound) + ")"; };
  if (r.max_force_residual > bound)
    return "force residual " + format_number(r.max_force_residual, 3) + " P a^2" + limit();
  if (r.max_moment_residual > bound)
    return "moment residual " + format_number(r.max_moment_residual, 3) + " P a^3" + limit();
  if (r.stress_error > bound)
    return "stress error |sigma_aa - P|/P = " + format_number(r.stress_error, 3) + limit();
  if (r.kinetic_energy > bound)
    return "kinetic energy " + format_number(r.kinetic_energy, 3) + " P a^3 per grain" + limit();
  return {};
}

}  // namespace

void require_enough_grains(const Packing& p) {
  double d_max = 0.0;
  for (double r : p.radius) d_max = std::max(d_max, 2.0 * r);
  const double reachable = p.solid_volume() / std::pow(2.0 * d_max, 3);
  if (reachable >= kMinNetworkSolidFraction) return;
  const double per_grain = reachable / p.size();
  const long needed = static_cast<long>(std::ceil(kMinNetworkSolidFraction / per_grain));
  throw InputError(std::to_string(p.size()) + " grains cannot hold a stress: in a periodic cell "
                   "longer than two largest diameters they fill at most Phi = " +
                   format_number(reachable, 3) + ", short of any contact network (Phi >= " +
                   format_number(kMinNetworkSolidFraction) + "); at least " +
                   std::to_string(needed) + " grains of these sizes are needed");
}

std::string runaway_check(const Packing& p, const EquilibriumReport& residual,
                          double max_normal_stiffness, long step, const RunawayLimits& limits) {
  const auto at = [step] { return "step " + std::to_string(step) + ": "; };  // on failure only
  std::string what = non_finite_quantity(p);
  if (!what.empty()) return at() + what;
  const double phi = p.solid_fraction();
  if (phi > limits.max_solid_fraction)
    return at() + "solid fraction " + format_number(phi, 4) + " > " +
           format_number(limits.max_solid_fraction) + " (the cell shrank past any packing; " +
           std::to_string(p.size()) + " grains hold no stress in it)";
  if (max_normal_stiffness > 0.0 &&
      overlap_ratio_bound(p, max_normal_stiffness) > limits.max_overlap_ratio) {
    const WorstOverlap w = worst_overlap(p);
    if (w.ratio > limits.max_overlap_ratio)
      return at() + "grains " + std::to_string(w.i) + " and " + std::to_string(w.j) +
             " overlap by h/a = " + format_number(w.ratio, 3) + ", past the small-strain bound " +
             format_number(limits.max_overlap_ratio) + " of the Hertz law";
  }
  what = out_of_scale_load(residual, limits.max_load_ratio);
  if (!what.empty()) return at() + what;
  if (!std::isfinite(residual.max_force_residual)) return at() + "non-finite forces";
  return {};
}

}  // namespace granpack
