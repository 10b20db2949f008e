#include "predict/homogeneous_strain.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "contact/hertz_mindlin.hpp"
#include "contact/neighbor_list.hpp"
#include "model/errors.hpp"

namespace granpack {

namespace {
std::string short_number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
}  // namespace

void HomogeneousStrainOptions::validate() const {
  require_range("homogeneous_strain.initial_gap", initial_gap, 0.0, 1.0 + 1e-12, false);
  require_range("homogeneous_strain.contact_tolerance", contact_tolerance, 0.0, 1e-3, true);
  if (!(initial_gap > contact_tolerance))
    throw InputError("homogeneous_strain.initial_gap = " + short_number(initial_gap) +
                     ": must exceed contact_tolerance (" + short_number(contact_tolerance) +
                     ")");
}

HomogeneousStrainPredictor::HomogeneousStrainPredictor(const Packing& reference,
                                                       const HomogeneousStrainOptions& options)
    : reference_(reference), options_(options) {
  options_.validate();
  if (reference.size() < 1) throw InputError("homogeneous strain predictor: empty packing");
  phi_ref_ = reference.solid_fraction();
  volume_ref_ = reference.cell.volume();
  modulus_ = reference.material.effective_modulus();
  contact_gap_ = options_.contact_tolerance * reference.mean_diameter();
  if (!(modulus_ > 0.0))
    throw InputError("homogeneous strain predictor: the material's E/(1 - nu^2) = " +
                     short_number(modulus_) + ": must be > 0");
  gather(options_.initial_gap * reference.mean_diameter());
}

void HomogeneousStrainPredictor::gather(double gap) {
  const Packing& p = reference_;
  max_radius_sum_ = 2.0 * *std::max_element(p.radius.begin(), p.radius.end());
  // Each pair counts once, by its nearest image: the distances gathered must stay below
  // half the cell's shortest side.
  const double a = p.mean_diameter();
  if (max_radius_sum_ + gap >= 0.5 * p.cell.length.minCoeff())
    throw InputError("homogeneous strain predictor: the prediction needs pairs up to " +
                     short_number((max_radius_sum_ + gap) / a) + " a apart, more than half " +
                     "the cell's shortest side (" +
                     short_number(0.5 * p.cell.length.minCoeff() / a) +
                     " a): the cell is too small for this strain (a larger packing is needed)");
  NeighborList list;
  list.build(p.position, p.radius, p.cell, gap * (1.0 + 1e-9) + 1e-12 * p.mean_diameter());
  distance_.clear();
  radius_sum_.clear();
  eff_radius_.clear();
  touching_.clear();
  for (std::size_t c = 0; c < list.size(); ++c) {
    const int i = list.first()[c], j = list.second()[c];
    const double r = p.separation(i, j).norm();  // with the sub-ulp parts of the positions
    const double s = p.radius[i] + p.radius[j];
    if (r - s >= gap) continue;
    distance_.push_back(r);
    radius_sum_.push_back(s);
    eff_radius_.push_back(p.radius[i] * p.radius[j] / s);
    touching_.push_back(s - r > 0.0 || (contact_gap_ > 0.0 && r - s <= contact_gap_));
  }
  gathered_gap_ = gap;
}

// Pairs not listed have r - s >= gap, so they touch (lambda r - s <= t, t the contact
// tolerance) only for lambda <= (s + t) / (s + gap): the list is complete for
// lambda >= (max s + t) / (max s + gap).
double HomogeneousStrainPredictor::smallest_valid_lambda() const {
  return (max_radius_sum_ + contact_gap_) / (max_radius_sum_ + gathered_gap_);
}

StrainPrediction HomogeneousStrainPredictor::evaluate(double lambda) const {
  StrainPrediction out;
  out.lambda = lambda;
  out.phi = phi_ref_ / (lambda * lambda * lambda);
  double virial = 0.0, force_sum = 0.0;  // sum N lambda r (N m), sum N (N)
  for (std::size_t k = 0; k < distance_.size(); ++k) {
    const double d = lambda * distance_[k];
    const double h = radius_sum_[k] - d;
    if (h > 0.0 || (contact_gap_ > 0.0 && -h <= contact_gap_)) {
      // eq. (1): N = (2/3) E~ sqrt(R*) h^(3/2) (0 for a touching pair at h <= 0)
      const double N = hertz_normal_force(modulus_, eff_radius_[k], h);
      virial += N * d;
      force_sum += N;
      ++out.contacts;
      if (!touching_[k]) ++out.closed;
    } else if (touching_[k]) {
      ++out.opened;
    }
  }
  out.pressure = virial / (3.0 * lambda * lambda * lambda * volume_ref_);
  out.kappa = out.pressure > 0.0 ? std::pow(modulus_ / out.pressure, 2.0 / 3.0) : 0.0;
  out.z = 2.0 * static_cast<double>(out.contacts) / reference_.size();
  out.mean_normal_force = out.contacts > 0 ? force_sum / out.contacts : 0.0;
  return out;
}

StrainPrediction HomogeneousStrainPredictor::at_phi(double phi) {
  require_range("homogeneous strain predictor: phi", phi, 0.0, 1.0, false);
  const double lambda = std::cbrt(phi_ref_ / phi);
  if (lambda < smallest_valid_lambda()) {
    // The gap that closes at this lambda for the largest pair, with a margin.
    gather(1.01 * (max_radius_sum_ * (1.0 / lambda - 1.0) + contact_gap_ / lambda));
  }
  return evaluate(lambda);
}

StrainPrediction HomogeneousStrainPredictor::at_pressure(double pressure) {
  if (!(pressure > 0.0) || !std::isfinite(pressure))
    throw InputError("homogeneous strain predictor: pressure = " + short_number(pressure) +
                     " Pa: must be > 0");
  double lo = smallest_valid_lambda();
  while (evaluate(lo).pressure < pressure) {
    // Widen the listed gaps until the pressure is bracketed, up to lambda = 1/2 (or the
    // largest gap the cell allows).
    const double widest = std::min(
        max_radius_sum_, 0.5 * reference_.cell.length.minCoeff() - max_radius_sum_ * (1.0 + 1e-9));
    if (lo <= 0.5 || gathered_gap_ >= widest)
      throw InputError("homogeneous strain predictor: pressure = " + short_number(pressure) +
                       " Pa is not reached by shrinking the distances to lambda = " +
                       short_number(lo) + (lo > 0.5 ? " (as far as the cell allows)" : "") +
                       " (P = " + short_number(evaluate(lo).pressure) + " Pa there)");
    gather(std::min(2.0 * gathered_gap_, widest));
    lo = std::max(0.5, smallest_valid_lambda());
  }
  // P(lambda) = 0 once the most compressed listed pair has opened, lambda >= max s / r
  // over the list as it now is (pairs not listed touch only below lo).
  double hi = lo;
  for (std::size_t k = 0; k < distance_.size(); ++k)
    hi = std::max(hi, radius_sum_[k] / distance_[k]);
  if (hi <= lo) return evaluate(lo);
  // P falls as lambda grows: bisection on [lo, hi], P(lo) >= pressure > P(hi) = 0, to the
  // last bit of lambda (just past touching, P ~ h^(3/2) with h ~ 1e-5 a at 10 kPa: a
  // relative error e of lambda is ~1.5 e / 1e-5 of P).
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    if (evaluate(mid).pressure >= pressure)
      lo = mid;
    else
      hi = mid;
  }
  return evaluate(lo);
}

}  // namespace granpack
