#include "protocol/result_json.hpp"

#include <cmath>
#include <vector>

namespace granpack {

nlohmann::json dem_result_json(const StateReport& report, const DemSummary* s,
                               double wall_seconds) {
  nlohmann::json j = to_json(report);
  j["steps"] = s ? s->steps : 0;
  j["wall_seconds"] = wall_seconds;
  if (s) {
    j["termination"] = to_string(s->termination);
    j["message"] = s->message;
  }
  return j;
}

nlohmann::json relax_result_json(const StateReport& report, const RelaxSummary& s,
                                 double wall_seconds) {
  nlohmann::json j = to_json(report);
  j["solver"] = to_string(s.solver);
  SolveCost::for_each_count(s, [&j](const char* name, long count) { j[name] = count; });
  j["stagnated_solves"] = s.stagnated_solves;
  j["dem_rebuilds"] = s.dem_rebuilds;
  j["dem_simulated_time"] = s.dem_simulated_time;
  j["minimizer_steps"] = s.minimizer_steps;
  j["steps"] = s.dem_steps;
  j["min_stress_ratio"] =
      std::isnan(s.min_stress_ratio) ? nlohmann::json() : nlohmann::json(s.min_stress_ratio);
  j["solver_seconds"] = s.wall_seconds;
  j["seconds"] = {{"dem", s.dem_seconds},
                  {"newton", s.newton_seconds},
                  {"newton_assembly", s.assembly_seconds},
                  {"newton_linear_solves", s.linear_seconds},
                  {"newton_factorizations", s.factorization_seconds}};
  j["wall_seconds"] = wall_seconds;
  j["termination"] = to_string(s.termination);
  j["message"] = s.message;
  return j;
}

void add_strained_cell_json(const Vec3& strain, const Eigen::Matrix<double, 6, 1>& stress,
                            nlohmann::json& j) {
  j["strain"] = std::vector<double>(strain.data(), strain.data() + 3);
  j["stress_voigt"] = std::vector<double>(stress.data(), stress.data() + 6);
}

nlohmann::json moduli_result_json(const ElasticModuli& m, ContactTreatment contacts) {
  nlohmann::json j;
  j["rigid"] = m.rigid;
  j["message"] = m.message;
  j["contacts"] = to_string(contacts);
  nlohmann::json C = nlohmann::json::array();
  for (int r = 0; r < 6; ++r) {
    std::vector<double> row(6);
    for (int c = 0; c < 6; ++c) row[c] = m.stiffness(r, c);
    C.push_back(row);
  }
  const auto if_rigid = [&m](const nlohmann::json& v) { return m.rigid ? v : nlohmann::json(); };
  j["stiffness_tensor"] = if_rigid(C);
  j["bulk_modulus"] = if_rigid(m.bulk);
  j["shear_modulus"] = if_rigid(m.shear);
  j["bulk_modulus_voigt"] = m.bulk_voigt;
  j["shear_modulus_voigt"] = m.shear_voigt;
  j["positive_definite"] = m.positive_definite;
  j["lowest_eigenvalues"] = m.eigenvalues;
  j["mean_contact_stiffness"] = m.mean_contact_stiffness;
  j["rattlers"] = m.rattlers;
  j["contacts_touching"] = m.contacts;
  j["unknowns"] = m.unknowns;
  j["trivial_mechanisms"] = m.trivial_mechanisms;
  j["residual"] = {{"force", m.residual.max_force_residual},
                   {"moment", m.residual.max_moment_residual},
                   {"stress", m.residual.stress_error}};
  j["seconds"] = {{"assembly", m.assembly_seconds},
                  {"factorization", m.factorization_seconds},
                  {"solves", m.solve_seconds},
                  {"eigenvalues", m.eigen_seconds}};
  return j;
}

nlohmann::json bond_order_json(const BondOrder& bo) {
  return {{"r_cut", bo.r_cut},       {"bonds", bo.bonds},
          {"mean_neighbors", bo.mean_neighbors}, {"Q4", bo.Q4},
          {"Q6", bo.Q6},             {"mean_q4", bo.mean_q4},
          {"mean_q6", bo.mean_q6},   {"crystal_like", bo.crystal_like},
          {"crystal_fraction", bo.crystal_fraction}};
}

nlohmann::json force_bounds_json(const ForceBounds& fb, const ContactForces& forces) {
  nlohmann::json list = nlohmann::json::array();
  for (const ContactForceBound& b : fb.bounds)
    list.push_back({{"contact", b.contact}, {"i", forces.i[b.contact]},
                    {"j", forces.j[b.contact]}, {"N", b.actual}, {"N_min", b.lower},
                    {"N_max", b.upper}, {"N_min_certified", b.lower_certified},
                    {"N_max_certified", b.upper_certified}, {"solved", b.solved}});
  return {{"mean_force", fb.mean_force}, {"pressure", fb.pressure},
          {"seconds", fb.seconds}, {"interrupted", fb.interrupted},
          {"contacts", list}};
}

nlohmann::json min_energy_json(const MinEnergyForces& me) {
  return {{"energy", me.energy},
          {"actual_energy", me.actual_energy},
          {"mean_force", me.mean_force},
          {"pressure", me.pressure},
          {"mean_abs_difference", me.mean_abs_difference},
          {"rms_difference", me.rms_difference},
          {"max_abs_difference", me.max_abs_difference},
          {"mean_tangential_difference", me.mean_tangential_difference},
          {"sliding", me.sliding},
          {"actual_sliding", me.actual_sliding},
          {"contacts", me.contact.size()},
          {"equality_residual", me.equality_residual},
          {"solved", me.solved},
          {"interrupted", me.interrupted},
          {"iterations", me.iterations},
          {"seconds", me.seconds}};
}

nlohmann::json rigidity_json(const RigidityReport& rig) {
  return {{"grains", rig.grains},
          {"contacts", rig.contacts},
          {"sliding", rig.sliding},
          {"unknowns", rig.unknowns},
          {"dofs", rig.dofs},
          {"rank", rig.rank},
          {"force_indeterminacy", rig.force_indeterminacy},
          {"mechanisms", rig.mechanisms},
          {"unknowns_sliding", rig.unknowns_sliding},
          {"rank_sliding", rig.rank_sliding},
          {"force_indeterminacy_sliding", rig.force_indeterminacy_sliding},
          {"mechanisms_sliding", rig.mechanisms_sliding},
          {"seconds", rig.seconds}};
}

}  // namespace granpack
