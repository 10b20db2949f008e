#include "network/min_energy_forces.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "contact/hertz_mindlin.hpp"
#include "model/errors.hpp"
#include "network/admissible_forces.hpp"
#include "network/rigidity.hpp"

namespace granpack {

void MinEnergyForcesOptions::validate() const {
  backbone.validate();
  require_range("min_energy_forces.tolerance", tolerance, 0.0, 1e-2 * (1.0 + 1e-12), false);
  require_range("min_energy_forces.max_iterations", max_iterations, 1.0, 1e5 + 1e-9, true);
  require_range("min_energy_forces.sliding_tolerance", sliding_tolerance, 0.0, 1.0, true);
  if (!(sliding_tolerance < 1.0))
    throw InputError("min_energy_forces.sliding_tolerance must be below 1, got " +
                     std::to_string(sliding_tolerance));
}

MinEnergyForces min_energy_forces(const Packing& p, const ContactForces& f,
                                  const MinEnergyForcesOptions& o) {
  o.validate();
  const auto t0 = std::chrono::steady_clock::now();
  AdmissibleForces set(p, f, o.backbone, "minimum-energy forces");
  const std::vector<int>& column = set.column();
  const int per = set.per_contact();
  const int nc = set.contacts();
  const double mu = p.material.friction;
  const double mean = set.mean_force();

  MinEnergyForces out;
  out.mean_force = mean;
  out.pressure = set.pressure();
  // Per backbone contact (in column order): k_c, K_T,c and the weights.
  std::vector<double> k(nc), kt(nc);
  out.contact.assign(nc, -1);
  for (std::size_t c = 0; c < f.size(); ++c) {
    if (column[c] < 0) continue;
    const int q = column[c] / per;
    const PairParams pp = PairParams::make(p.material, p.radius[f.i[c]], p.radius[f.j[c]],
                                           p.mass(f.i[c]), p.mass(f.j[c]));
    k[q] = (2.0 / 3.0) * pp.modulus * std::sqrt(pp.eff_radius);  // N = k h^{3/2}, N m^{-3/2}
    kt[q] = pp.tangential_ratio * hertz_normal_stiffness(pp.modulus, pp.eff_radius, f.overlap[c]);
    out.contact[q] = static_cast<int>(c);
  }
  const double k_ref = k[0];
  const double w_unit = std::pow(mean, 5.0 / 3.0) / std::cbrt(k_ref * k_ref);  // J
  Eigen::VectorXd wn(nc), wt(nc);
  for (int q = 0; q < nc; ++q) {
    wn[q] = std::cbrt((k_ref / k[q]) * (k_ref / k[q]));
    wt[q] = mean * mean / (kt[q] * w_unit);
  }
  // W* of a network x (in <N>), J.
  auto energy = [&](const Eigen::VectorXd& x) {
    return scaled_complementary_energy(x.data(), x.size(), per, wn, wt) * w_unit;
  };

  AdmissibleSolveOptions so;
  so.tolerance = o.tolerance;
  so.max_iterations = o.max_iterations;
  so.interrupted = o.interrupted;
  const AdmissibleSolution s = set.minimum_energy(wn, wt, so);
  out.solved = s.solved;
  out.interrupted = s.interrupted;
  out.iterations = s.iterations;
  out.equality_residual = set.equality_residual(s.x);
  out.energy = energy(s.x);
  out.actual_energy = energy(set.actual());

  out.normal.resize(nc);
  out.tangential.assign(nc, Vec3::Zero());
  double sum_abs = 0.0, sum_sq = 0.0, sum_t = 0.0;
  for (int q = 0; q < nc; ++q) {
    const int c = out.contact[q];
    const double n_star = std::max(0.0, s.x[q * per]) * mean;
    out.normal[q] = n_star;
    if (per == 3) {
      Vec3 t1, t2;
      tangent_basis(f.normal[c], t1, t2);
      out.tangential[q] = mean * (s.x[q * per + 1] * t1 + s.x[q * per + 2] * t2);
      const double limit = (1.0 - o.sliding_tolerance) * mu;
      if (out.tangential[q].norm() >= limit * n_star) ++out.sliding;
      if (f.tangential[c].norm() >= limit * f.normal_force[c]) ++out.actual_sliding;
      sum_t += (out.tangential[q] - f.tangential[c]).norm();
    }
    const double d = n_star - f.normal_force[c];
    sum_abs += std::abs(d);
    sum_sq += d * d;
    out.max_abs_difference = std::max(out.max_abs_difference, std::abs(d) / mean);
  }
  out.mean_abs_difference = sum_abs / (nc * mean);
  out.rms_difference = std::sqrt(sum_sq / nc) / mean;
  out.mean_tangential_difference = sum_t / (nc * mean);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace granpack
