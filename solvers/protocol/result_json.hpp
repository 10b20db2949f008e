#pragma once
// The JSON objects of `granpack prepare|relax|analyze --json` (docs/cli.md), built in one
// place so that the CLI and the Python module (tools/python) give the same keys and values.
#include <nlohmann/json.hpp>

#include "analysis/state_report.hpp"
#include "dem/dem_options.hpp"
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

// The "rigidity" object of analyze --rigidity --json.
nlohmann::json rigidity_json(const RigidityReport& rigidity);

}  // namespace granpack
