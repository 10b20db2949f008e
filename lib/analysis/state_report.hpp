#pragma once
// Everything the CLI reports about one state: stress, kappa, Phi, coordination and
// rattlers, force statistics, and the equilibrium residuals of section III.A.
//
// Undefined values are NaN or +inf in the struct (null in JSON): kappa when the mean
// stress is not positive; the reduced residuals when no positive reference pressure exists.
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/backbone.hpp"
#include "analysis/contact_stress.hpp"
#include "analysis/equilibrium.hpp"
#include "analysis/force_statistics.hpp"
#include "contact/static_forces.hpp"
#include "model/packing.hpp"
#include "model/vec.hpp"

namespace granpack {

struct AnalysisOptions {
  BackboneOptions backbone;      // rattler rule (analysis/backbone.hpp)
  EquilibriumCriteria criteria;  // eps_F, eps_E of section III.A
  void validate() const;
};

struct StateReport {
  int n = 0;                   // grains
  double pressure = 0;         // mean stress tr(sigma)/3, Pa
  Mat3 stress = Mat3::Zero();  // eq. (5), compressive positive, kinetic term included, Pa
  double kappa = 0;            // (E~/P)^(2/3), eq. (6), P = the mean stress
  double phi = 0;              // solid fraction, sum of sphere volumes / Omega
  double z = 0;                // 2 N_c / n, section II.C
  double z_star = 0;           // z / (1 - x0), backbone coordination
  double x0 = 0;               // rattler fraction
  int contacts = 0;            // force-carrying contacts N_c
  int touching = 0;            // all touching pairs (h > 0)
  int rattlers = 0;
  int min_contacts = 0;                // k_min used by the rattler rule
  ForceStatistics forces;              // <N>, Z(2) eq. (11), M1, M2 over the backbone
  ContactStressPeak contact_stress;    // largest Hertz p_max and tau_max, eqs. (8)-(9)
  double reference_pressure = 0;       // P of the equilibrium criteria, Pa (NaN if none)
  EquilibriumReport equilibrium;       // residuals in P a^2, P a^3, relative stress, P a^3
  bool residuals_from_solver = false;  // equilibrium was handed in, not recomputed here
};

// pressure_for_criteria: the target P of the equilibrium test, Pa. If <= 0, the packing's
// `pressure` field is used, and if that is 0 too, the mean stress.
// solver_residuals: if not null, reported as the equilibrium check instead of the
// residuals computed here from the static contact forces (e.g. the DEM solver's own
// totals, viscous forces included).
// Throws InputError on an invalid packing or options, or a non-finite pressure.
StateReport analyze_state(const Packing& packing, double pressure_for_criteria,
                          const AnalysisOptions& options = {},
                          const EquilibriumReport* solver_residuals = nullptr);

// Same, with the static contact forces of `packing` already computed
// (compute_static_forces).
StateReport analyze_state(const Packing& packing, const ContactForces& forces,
                          double pressure_for_criteria, const AnalysisOptions& options = {},
                          const EquilibriumReport* solver_residuals = nullptr);

// Keys, exactly: n, pressure, stress ([s11, s22, s33]), kappa, phi, z, z_star, x0,
// contacts, Z2, M1, M2, max_force_residual, max_moment_residual, stress_error,
// kinetic_energy, equilibrium, p_max, tau_max (Pa), max_overlap (h / (R_i + R_j)). Units
// as in StateReport.
nlohmann::json to_json(const StateReport& report);

// A readable multi-line summary for the terminal (ends with a newline).
std::string format_report(const StateReport& report);

}  // namespace granpack
