#include "preparation_record.hpp"

#include <cstdio>

#include "analysis/state_report.hpp"
#include "io/state_io.hpp"
#include "model/errors.hpp"
#include "progress.hpp"
#include "protocol/cycle_run.hpp"

namespace granpack::cli {

namespace fs = std::filesystem;

nlohmann::json to_json(const PreparationStage& s) {
  return {{"tap", s.tap}, {"phase", to_string(s.phase)}, {"agitation_steps", s.agitation_steps}};
}

std::optional<PreparationResume> resume_point(const nlohmann::json& record,
                                              const PreparationFiles& files,
                                              const std::string& protocol, std::string* why) {
  auto no = [why](const std::string& reason) {
    if (why) *why = reason;
    return std::nullopt;
  };
  const std::string termination = record.value("termination", "");
  if (termination == "converged") return no("it has converged");
  if (!fs::exists(files.unfinished))
    return no(files.unfinished.string() + ", its last state, is missing");
  PreparationResume r;
  try {
    if (record.contains("stage")) {
      const nlohmann::json& s = record.at("stage");
      r.stage.tap = s.at("tap").get<int>();
      r.stage.phase = phase_from_string(s.at("phase").get<std::string>());
      r.stage.agitation_steps = s.at("agitation_steps").get<long>();
    } else if (protocol == "C" || protocol == "c") {
      return no("the record has no stage (written by an older granpack) and protocol C has "
                "several");
    } else {
      r.stage.phase = PreparationStage::Phase::Recompression;  // A, B, D: one stage
    }
    r.steps = record.value("steps", 0L);
    r.wall_seconds = record.value("wall_seconds", 0.0);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(files.record.string() + ": malformed preparation record (" + e.what() +
                     "); delete it to start the preparation over");
  }
  r.packing = read_state(files.unfinished.string());
  return r;
}

namespace {

nlohmann::json record_of(const nlohmann::json& params, const std::string& termination,
                         const std::string& message, const PreparationStage& stage,
                         long steps, double wall) {
  return {{"parameters", params}, {"termination", termination}, {"message", message},
          {"stage", to_json(stage)}, {"steps", steps}, {"wall_seconds", wall}};
}

}  // namespace

PreparationResult run_recorded_preparation(const PreparationOptions& options,
                                           const nlohmann::json& params,
                                           const PreparationFiles& files,
                                           const PreparationResume* from,
                                           const std::string& label, bool quiet) {
  PreparationOptions prep = options;
  ProgressPrinter printer(quiet, label);
  prep.dem.progress = [&printer](const DemProgress& pr) { printer(pr); };
  prep.dem.progress_seconds = printer.interval_seconds();
  prep.dem.interrupted = interrupted;
  prep.checkpoint = [&](const PreparationResume& c) {
    // The state first: a record never points at a state older than itself.
    write_state(c.packing, files.unfinished.string());
    write_text_atomic(files.record.string(),
                      record_of(params, "running", "checkpoint", c.stage, c.steps,
                                c.wall_seconds).dump(2) + "\n");
  };
  if (from && !quiet)
    std::fprintf(stderr, "%s: resuming from %s (tap %d, %s, %ld DEM steps done)\n",
                 label.c_str(), files.unfinished.c_str(), from->stage.tap,
                 to_string(from->stage.phase).c_str(), from->steps);
  const PreparationResult r = prepare(prep, from);
  const StateReport rep = analyze_state(r.packing, prep.pressure, {}, &r.summary.residual);
  const bool done = r.summary.equilibrium();
  write_state(r.packing, (done ? files.state : files.unfinished).string());
  nlohmann::json j = record_of(params, to_string(r.summary.termination), r.summary.message,
                               r.stage, r.summary.steps, r.summary.wall_seconds);
  j["report"] = to_json(rep);
  write_text_atomic(files.record.string(), j.dump(2) + "\n");
  return r;
}

}  // namespace granpack::cli
