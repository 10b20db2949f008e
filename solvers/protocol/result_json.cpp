#include "protocol/result_json.hpp"

#include <cmath>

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
