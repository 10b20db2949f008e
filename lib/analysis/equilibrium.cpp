#include "analysis/equilibrium.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "model/errors.hpp"

namespace granpack {

std::string to_string(CriteriaMode mode) {
  switch (mode) {
    case CriteriaMode::Strict: return "strict";
    case CriteriaMode::Paper: return "paper";
  }
  return "?";
}

CriteriaMode criteria_mode_from_string(const std::string& s) {
  if (s == "strict") return CriteriaMode::Strict;
  if (s == "paper") return CriteriaMode::Paper;
  throw InputError("criteria = '" + s + "': must be one of strict, paper");
}

void EquilibriumCriteria::validate() const {
  check_fields(*this, "EquilibriumCriteria");
}

double kinetic_energy(const Packing& p, bool include_affine) {
  // The velocities of eq. (5) include the affine field eps_dot . x: its mean square about
  // the cell centre is sum_a eps_dot_a^2 L_a^2 / 12 per unit mass. Counting it keeps a
  // state whose cell still moves (its viscous forces load the stress) from passing.
  const double affine =
      include_affine ? p.cell.strain_rate.cwiseProduct(p.cell.length).squaredNorm() / 12.0 : 0.0;
  double e = 0.0;
  for (int k = 0; k < p.size(); ++k)
    e += 0.5 * p.mass(k) * (p.velocity[k].squaredNorm() + affine) +
         0.5 * p.inertia(k) * p.angular_velocity[k].squaredNorm();
  return e;
}

EquilibriumReport check_equilibrium(const Packing& p, const std::vector<Vec3>& force,
                                    const std::vector<Vec3>& moment, const Mat3& stress,
                                    double pressure, const EquilibriumCriteria& c) {
  EquilibriumReport r;
  const double a = p.mean_diameter();
  const double f_unit = pressure * a * a, m_unit = f_unit * a;
  double fmax = 0.0, mmax = 0.0;
  for (int k = 0; k < p.size(); ++k) {
    fmax = std::max(fmax, force[k].cwiseAbs().maxCoeff());
    mmax = std::max(mmax, moment[k].cwiseAbs().maxCoeff());
  }
  r.max_force_residual = fmax / f_unit;
  r.max_moment_residual = mmax / m_unit;
  for (int d = 0; d < 3; ++d)
    r.stress_error = std::max(r.stress_error, std::abs(stress(d, d) - pressure) / pressure);
  const bool affine = c.mode == CriteriaMode::Strict;
  r.kinetic_energy = kinetic_energy(p, affine) / p.size() / m_unit;
  // A non-finite load, stress or pressure is never an equilibrium: NaN is carried into
  // the residual (std::max drops it) and the comparisons below then fail.
  bool finite = std::isfinite(pressure) && pressure > 0.0 && stress.allFinite();
  for (int k = 0; k < p.size() && finite; ++k)
    finite = force[k].allFinite() && moment[k].allFinite();
  if (!finite) r.max_force_residual = std::numeric_limits<double>::quiet_NaN();
  r.equilibrium = finite && r.max_force_residual < c.tol_force &&
                  r.max_moment_residual < c.tol_force && r.stress_error < c.tol_force &&
                  r.kinetic_energy < c.tol_energy;
  return r;
}

EquilibriumReport check_equilibrium(const Packing& p, const DynamicLoads& loads,
                                    double pressure, const EquilibriumCriteria& c) {
  // Strict: near rest the viscous force zeta sqrt(2 m K_N) hdot (eq. (2), large for stiff
  // contacts) can balance an elastic imbalance, or carry part of P while the cell still
  // moves, which the static network written to a file would not. Paper: the total loads.
  if (c.mode == CriteriaMode::Paper)
    return check_equilibrium(p, loads.total_force, loads.moment, loads.total_stress, pressure, c);
  return check_equilibrium(p, loads.elastic_force, loads.moment, loads.elastic_stress, pressure, c);
}

}  // namespace granpack
