#include "analysis/state_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "model/errors.hpp"

namespace granpack {

void AnalysisOptions::validate() const {
  backbone.validate();
  criteria.validate();
}

namespace {

void validate_input(const Packing& packing, double pressure_for_criteria,
                    const AnalysisOptions& options) {
  options.validate();
  packing.validate();
  if (!std::isfinite(pressure_for_criteria))
    throw InputError("analyze_state: pressure_for_criteria = " +
                     format_number(pressure_for_criteria) + ": must be finite");
}

StateReport analyze_valid(const Packing& packing, const ContactForces& forces,
                          double pressure_for_criteria, const AnalysisOptions& options,
                          const EquilibriumReport* solver_residuals) {
  const double nan = std::numeric_limits<double>::quiet_NaN();

  // First: it also checks that the contact rows index grains of this packing.
  const Backbone backbone = find_backbone(packing, forces, options.backbone);

  StateReport r;
  r.n = packing.size();
  r.touching = static_cast<int>(forces.size());
  r.phi = packing.solid_fraction();

  // Stress, eq. (5), over all touching pairs; P = tr(sigma)/3; kappa, eq. (6).
  r.stress = stress_tensor(packing, forces);
  r.pressure = r.stress.trace() / 3.0;
  r.kappa = r.pressure > 0.0 ? reduced_stiffness(packing.material, r.pressure)
                             : std::numeric_limits<double>::infinity();

  r.contacts = backbone.n_contacts;
  r.rattlers = backbone.n_rattlers;
  r.min_contacts = backbone.min_contacts;
  r.z = backbone.coordination();
  r.z_star = backbone.backbone_coordination();
  r.x0 = backbone.rattler_fraction();
  r.forces = force_statistics(forces, backbone);
  r.contact_stress = contact_stress_peak(packing, forces);  // eqs. (8)-(9)

  double p_ref = pressure_for_criteria;
  if (!(p_ref > 0.0)) p_ref = packing.pressure;
  if (!(p_ref > 0.0)) p_ref = r.pressure;
  r.reference_pressure = p_ref > 0.0 ? p_ref : nan;

  if (solver_residuals) {
    r.equilibrium = *solver_residuals;
    r.residuals_from_solver = true;
    // A stress that is not finite is never an equilibrium, whoever computed the residuals.
    if (!r.stress.allFinite()) r.equilibrium.equilibrium = false;
  } else if (p_ref > 0.0) {
    std::vector<Vec3> force, moment;
    accumulate_grain_loads(packing, forces, force, moment);
    r.equilibrium = check_equilibrium(packing, force, moment, r.stress, p_ref, options.criteria);
  } else {
    r.equilibrium.max_force_residual = nan;
    r.equilibrium.max_moment_residual = nan;
    r.equilibrium.stress_error = nan;
    r.equilibrium.kinetic_energy = nan;
    r.equilibrium.equilibrium = false;
  }
  return r;
}

}  // namespace

StateReport analyze_state(const Packing& packing, double pressure_for_criteria,
                          const AnalysisOptions& options,
                          const EquilibriumReport* solver_residuals) {
  validate_input(packing, pressure_for_criteria, options);
  return analyze_valid(packing, compute_static_forces(packing), pressure_for_criteria, options,
                       solver_residuals);
}

StateReport analyze_state(const Packing& packing, const ContactForces& forces,
                          double pressure_for_criteria, const AnalysisOptions& options,
                          const EquilibriumReport* solver_residuals) {
  validate_input(packing, pressure_for_criteria, options);
  return analyze_valid(packing, forces, pressure_for_criteria, options, solver_residuals);
}

namespace {

// JSON has no NaN or infinity: undefined values are written as null.
nlohmann::json number_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json to_json(const StateReport& r) {
  nlohmann::json j;
  j["n"] = r.n;
  j["pressure"] = number_or_null(r.pressure);
  j["stress"] = {number_or_null(r.stress(0, 0)), number_or_null(r.stress(1, 1)),
                 number_or_null(r.stress(2, 2))};
  j["kappa"] = number_or_null(r.kappa);
  j["phi"] = number_or_null(r.phi);
  j["z"] = number_or_null(r.z);
  j["z_star"] = number_or_null(r.z_star);
  j["x0"] = number_or_null(r.x0);
  j["contacts"] = r.contacts;
  j["touching"] = r.touching;
  j["Z2"] = number_or_null(r.forces.Z2);
  j["M1"] = number_or_null(r.forces.M1);
  j["M2"] = number_or_null(r.forces.M2);
  j["max_force_residual"] = number_or_null(r.equilibrium.max_force_residual);
  j["max_moment_residual"] = number_or_null(r.equilibrium.max_moment_residual);
  j["stress_error"] = number_or_null(r.equilibrium.stress_error);
  j["kinetic_energy"] = number_or_null(r.equilibrium.kinetic_energy);
  j["equilibrium"] = r.equilibrium.equilibrium;
  j["p_max"] = number_or_null(r.contact_stress.p_max);
  j["tau_max"] = number_or_null(r.contact_stress.tau_max);
  j["max_overlap"] = number_or_null(r.contact_stress.overlap_ratio);
  return j;
}

std::string format_report(const StateReport& r) {
  std::string out;
  char line[256];
  auto add = [&](int len) { out.append(line, std::min<std::size_t>(len, sizeof line - 1)); };
  add(std::snprintf(line, sizeof line, "grains            %d, Phi = %.6f\n", r.n, r.phi));
  add(std::snprintf(line, sizeof line,
                    "stress            P = %.6g Pa  (s11 %.6g, s22 %.6g, s33 %.6g)\n", r.pressure,
                    r.stress(0, 0), r.stress(1, 1), r.stress(2, 2)));
  add(std::snprintf(line, sizeof line, "kappa             %.6g\n", r.kappa));
  add(std::snprintf(line, sizeof line,
                    "contacts          %d force-carrying of %d touching; %d rattlers "
                    "(k_min = %d)\n",
                    r.contacts, r.touching, r.rattlers, r.min_contacts));
  add(std::snprintf(line, sizeof line, "coordination      z = %.4f, z* = %.4f, x0 = %.2f %%\n", r.z,
                    r.z_star, 100.0 * r.x0));
  add(std::snprintf(line, sizeof line,
                    "forces            <N> = %.6g N, Z(2) = %.4f, M1 = %.4f, M2 = %.4f\n",
                    r.forces.mean_normal, r.forces.Z2, r.forces.M1, r.forces.M2));
  add(std::snprintf(line, sizeof line,
                    "contact stress    p_max = %.4g Pa, tau_max = %.4g Pa (largest, eqs. 8-9); "
                    "largest overlap h/a = %.3g\n",
                    r.contact_stress.p_max, r.contact_stress.tau_max, r.contact_stress.overlap_ratio));
  const std::string overlap = overlap_warning(r.contact_stress);
  if (!overlap.empty()) out += "WARNING           " + overlap + "\n";
  const EquilibriumReport& e = r.equilibrium;
  add(std::snprintf(line, sizeof line, "equilibrium       %s  (criteria at P = %.6g Pa%s)\n",
                    e.equilibrium ? "yes" : "NO", r.reference_pressure,
                    r.residuals_from_solver ? ", solver residuals" : ""));
  add(std::snprintf(line, sizeof line, "  max force       %.3e P a^2\n", e.max_force_residual));
  add(std::snprintf(line, sizeof line, "  max moment      %.3e P a^3\n", e.max_moment_residual));
  add(std::snprintf(line, sizeof line, "  stress error    %.3e\n", e.stress_error));
  add(std::snprintf(line, sizeof line, "  kinetic energy  %.3e P a^3 per grain\n",
                    e.kinetic_energy));
  return out;
}

}  // namespace granpack
