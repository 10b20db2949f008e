#pragma once
// The record of a preparation kept beside its state, so that the same command run again
// resumes an unfinished one instead of starting over (ensemble: DIR/sample-K/prepare.json,
// kept; prepare: OUT.resume.json, removed once the preparation has converged). It holds
// the parameters, how the run ended ("termination": converged, no_convergence,
// interrupted, numerical_failure, or "running" at a checkpoint), the stage it stands in,
// the DEM steps and wall time so far, the checkpoint state it belongs to ("state") and, at
// the end, the state's report.
//
// Checkpoint states alternate between two native files beside the record (RECORD-a.gps,
// RECORD-b.gps, RECORD = the record's path without ".json"): the new state goes to the
// slot the current record does not name, then the record is replaced, so a kill between
// the two writes leaves the old record with its own, intact state.
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "protocol/preparation.hpp"

namespace granpack::cli {

struct PreparationFiles {
  std::filesystem::path state;       // written when the preparation has converged
  std::filesystem::path unfinished;  // the user's copy of the last unfinished state (any
                                     // format; may be `state`)
  std::filesystem::path record;      // the JSON record
  std::filesystem::path slot(int k) const;  // checkpoint state k = 0, 1
};

nlohmann::json to_json(const PreparationStage& stage);

// Everything that decides the prepared state, as the record's "parameters" (a resume
// needs the same): the recorded fields of the preparation's list and of its DEM's
// (criteria included; the bounds on I are the preparation's), keyed by their keywords,
// which are the CLI options' names and the words handed to ensemble workers.
nlohmann::json preparation_parameters(const PreparationOptions& options);

// The record's "schema": 2 keys the parameters by the fields' keywords and records every
// field. A record without the number is schema 1 (granpack before the field lists:
// prepare and ensemble each recorded a hand-picked set).
constexpr int kPreparationSchema = 2;

// The "parameters" of a record of schema `schema` as schema `schema` + 1 records them:
// the protocol by its name, and the fields not recorded then at their defaults (the
// values they had then, but for an ensemble run with other DEM tuning, which it did not
// record). Throws InputError for an unknown schema.
nlohmann::json upgrade_preparation_parameters(const nlohmann::json& parameters, int schema);

// What an existing record means for a run with `params`: converged (the state is there
// to reuse), a resume point, or neither (no record; finished unusably; other parameters).
// With other parameters, refuse_other_parameters throws InputError naming both sets;
// otherwise the run starts over. Unless quiet, says on stderr why a record is not resumed.
// Malformed records throw InputError naming the file.
struct RecordCheck {
  bool converged = false;
  std::optional<PreparationResume> resume;
};
RecordCheck check_record(const PreparationFiles& files, const nlohmann::json& params,
                         const PreparationOptions& options, bool refuse_other_parameters,
                         const std::string& label, bool quiet);

// The gas's solid fraction recorded in `record` (a preparation record), when it differs
// from options.gas.solid_fraction: a run whose --phi0 was not given resumes a directory
// with the fraction it was made with (the default changed from 0.35 to 0.45), and says so
// in one line on stderr unless quiet. Returns whether it adopted one.
bool adopt_recorded_phi0(const std::filesystem::path& record, PreparationOptions& options,
                         const std::string& label, bool quiet);

// Runs the preparation (resumed from `from` when given) with progress lines labelled
// `label`, writing a checkpoint (state slot + record) every prep.dem.checkpoint_seconds
// and at every tap of C, and at the end the state (converged: files.state; else
// files.unfinished and a slot) and the record. keep_converged_record = false removes the
// record and the slots once the state is in equilibrium.
PreparationResult run_recorded_preparation(const PreparationOptions& prep,
                                           const nlohmann::json& params,
                                           const PreparationFiles& files,
                                           const PreparationResume* from,
                                           bool keep_converged_record,
                                           const std::string& label, bool quiet);

}  // namespace granpack::cli
