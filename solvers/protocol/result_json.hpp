#pragma once
// The JSON objects of `granpack prepare|relax|analyze|moduli --json` (docs/cli.md), built in one
// place so that the CLI and the Python module (tools/python) give the same keys and values.
#include <nlohmann/json.hpp>

#include "analysis/bond_order.hpp"
#include "analysis/state_report.hpp"
#include "dem/dem_options.hpp"
#include "model/vec.hpp"
#include "moduli/elastic_moduli.hpp"
#include "network/force_bounds.hpp"
#include "network/min_energy_forces.hpp"
#include "network/rigidity.hpp"
#include "relax/relaxer.hpp"

namespace granpack {

// to_json(report) with the DEM run's cost: steps, wall_seconds, and termination and message
// when `summary` is not null (prepare; analyze passes null).
nlohmann::json dem_result_json(const StateReport& report, const DemSummary* summary,
                               double wall_seconds);

// to_json(report) with what relax() did and cost (RelaxSummary): solver, iterations,
// factorizations, ..., seconds {dem, newton, ...}, termination, message.
nlohmann::json relax_result_json(const StateReport& report, const RelaxSummary& summary,
                                 double wall_seconds);

// relax --strain's keys in `j`: "strain" (e_a as given) and "stress_voigt" (the final
// Cauchy stress, Voigt xx yy zz yz xz xy, compressive positive, Pa).
void add_strained_cell_json(const Vec3& strain, const Eigen::Matrix<double, 6, 1>& stress,
                            nlohmann::json& j);

// granpack moduli --json: rigid, message, contacts (the treatment), stiffness_tensor (6 rows
// of 6, Pa), bulk_modulus, shear_modulus (null when not rigid), bulk_modulus_voigt,
// shear_modulus_voigt, positive_definite, lowest_eigenvalues (N/m), mean_contact_stiffness,
// rattlers, contacts_touching, unknowns, trivial_mechanisms, residual {force, moment,
// stress} and seconds {assembly, factorization, solves, eigenvalues}.
nlohmann::json moduli_result_json(const ElasticModuli& moduli, ContactTreatment contacts);

// The "bond_order" object of analyze --bond-order --json: r_cut, bonds, mean_neighbors, Q4,
// Q6, mean_q4, mean_q6, crystal_like, crystal_fraction (the per-grain values are not in it).
nlohmann::json bond_order_json(const BondOrder& bond_order);

// The "force_bounds" object of analyze --force-bounds K --json: mean_force, pressure,
// seconds, interrupted, and contacts (contact, i, j, N, N_min, N_max, their certified
// forms, solved: one object per contact bounded).
nlohmann::json force_bounds_json(const ForceBounds& bounds, const ContactForces& forces);

// The "min_energy" object of analyze --min-energy --json: energy, actual_energy,
// mean_force, pressure, the differences to the state's forces, sliding, actual_sliding,
// contacts, equality_residual, solved, interrupted, iterations, seconds.
nlohmann::json min_energy_json(const MinEnergyForces& min_energy);

// The "rigidity" object of analyze --rigidity --json.
nlohmann::json rigidity_json(const RigidityReport& rigidity);

}  // namespace granpack
