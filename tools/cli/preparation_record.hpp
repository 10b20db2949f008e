#pragma once
// The record of a preparation kept beside its state, so that the same command run again
// resumes an unfinished one instead of starting over (ensemble: DIR/sample-K/prepare.json,
// kept; prepare: OUT.resume.json, removed once the preparation has converged). It holds
// the parameters, how the run ended ("termination": converged, no_convergence,
// interrupted, numerical_failure, or "running" at a checkpoint), the stage it stands in,
// the DEM steps and wall time so far and, at the end, the state's report.
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "protocol/preparation.hpp"

namespace granpack::cli {

struct PreparationFiles {
  std::filesystem::path state;       // written when the preparation has converged
  std::filesystem::path unfinished;  // the last state of an unfinished one (may be `state`)
  std::filesystem::path record;      // the JSON record
};

nlohmann::json to_json(const PreparationStage& stage);

// The resume point a record offers: its unfinished state, stage and cost. Empty when the
// record is finished, its state file is missing, or it predates stages and the protocol
// has more than one (C); `why` then says which. Throws InputError on a malformed record.
std::optional<PreparationResume> resume_point(const nlohmann::json& record,
                                              const PreparationFiles& files,
                                              const std::string& protocol, std::string* why);

// Runs the preparation (resumed from `from` when given) with progress lines labelled
// `label`, writing the record and the unfinished state every prep.dem.checkpoint_seconds
// and at the end (converged: the state to files.state).
PreparationResult run_recorded_preparation(const PreparationOptions& prep,
                                           const nlohmann::json& params,
                                           const PreparationFiles& files,
                                           const PreparationResume* from,
                                           const std::string& label, bool quiet);

}  // namespace granpack::cli
