#include "preparation_record.hpp"

#include <chrono>
#include <cstdio>

#include "analysis/state_report.hpp"
#include "io/field_record.hpp"
#include "io/json_file.hpp"
#include "io/state_io.hpp"
#include "model/errors.hpp"
#include "progress.hpp"

namespace granpack::cli {

namespace fs = std::filesystem;

fs::path PreparationFiles::slot(int k) const {
  fs::path p = record;
  p.replace_extension();
  return p.string() + (k == 0 ? "-a.gps" : "-b.gps");
}

nlohmann::json to_json(const PreparationStage& s) {
  return {{"tap", s.tap}, {"phase", to_string(s.phase)}, {"agitation_steps", s.agitation_steps}};
}

nlohmann::json preparation_parameters(const PreparationOptions& o) {
  nlohmann::json p = nlohmann::json::object();
  record_fields(o, p);
  record_fields(o.dem.criteria, p);
  record_fields(o.dem, p, {"imax", "imax_contraction"});  // the preparation's own bound
  return p;
}

nlohmann::json upgrade_preparation_parameters(const nlohmann::json& was, int schema) {
  if (schema != 1)
    throw InputError("preparation record schema " + std::to_string(schema) + " is not one "
                     "this granpack reads (1 to " + std::to_string(kPreparationSchema) + ")");
  nlohmann::json now = preparation_parameters(PreparationOptions{});
  for (auto it = was.begin(); it != was.end(); ++it) now[it.key()] = it.value();
  if (was.contains("protocol") && was["protocol"].is_string())  // written as typed: "d"
    now["protocol"] = to_string(protocol_from_string(was["protocol"].get<std::string>()));
  return now;
}

namespace {

// The parameters of a record, upgraded to kPreparationSchema.
nlohmann::json current_parameters(const nlohmann::json& record) {
  nlohmann::json p = record.value("parameters", nlohmann::json::object());
  const int schema = record.value("schema", 1);
  if (schema > kPreparationSchema) upgrade_preparation_parameters(p, schema);  // throws
  for (int s = schema; s < kPreparationSchema; ++s) p = upgrade_preparation_parameters(p, s);
  return p;
}

// The resume point of an unfinished record, or empty with the reason in *why.
std::optional<PreparationResume> resume_point(const nlohmann::json& record,
                                              const PreparationFiles& files,
                                              const PreparationOptions& options,
                                              std::string* why) {
  using Phase = PreparationStage::Phase;
  PreparationResume r;
  fs::path state = files.unfinished;
  try {
    const std::string termination = record.value("termination", "");
    if (termination == "numerical_failure") {
      *why = "it ended in a numerical failure";
      return std::nullopt;
    }
    if (record.contains("state")) state = files.record.parent_path() / record.at("state").get<std::string>();
    if (record.contains("stage")) {
      const nlohmann::json& s = record.at("stage");
      r.stage.tap = s.at("tap").get<int>();
      r.stage.phase = phase_from_string(s.at("phase").get<std::string>());
      r.stage.agitation_steps = s.at("agitation_steps").get<long>();
    } else if (options.protocol == Protocol::C) {
      *why = "the record has no stage (written by an older granpack) and protocol C has several";
      return std::nullopt;
    } else {
      r.stage.phase = Phase::Recompression;  // A, B, D: one stage
    }
    const int taps = options.protocol == Protocol::C ? options.vibration.taps : 0;
    if (r.stage.tap < 0 || r.stage.tap > taps || r.stage.agitation_steps < 0 ||
        (r.stage.tap == 0 && r.stage.phase == Phase::Agitation))
      throw InputError("stage tap " + std::to_string(r.stage.tap) + " (" +
                       to_string(r.stage.phase) + ") does not exist in protocol " +
                       to_string(options.protocol) + " with " + std::to_string(taps) + " taps");
    r.steps = record.value("steps", 0L);
    r.wall_seconds = record.value("wall_seconds", 0.0);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(files.record.string() + ": malformed preparation record (" + e.what() +
                     "); delete it to start the preparation over");
  } catch (const InputError& e) {
    throw InputError(files.record.string() + ": " + e.what() +
                     "; delete it to start the preparation over");
  }
  if (!fs::exists(state)) {
    *why = state.string() + ", its state, is missing";
    return std::nullopt;
  }
  r.packing = read_state(state.string());
  return r;
}

nlohmann::json record_of(const nlohmann::json& params, const std::string& termination,
                         const std::string& message, const PreparationStage& stage,
                         long steps, double wall) {
  return {{"schema", kPreparationSchema}, {"parameters", params},
          {"termination", termination}, {"message", message},
          {"stage", to_json(stage)}, {"steps", steps}, {"wall_seconds", wall}};
}

// The converged state to files.state, and the record beside it (keep_record) or none;
// the checkpoint slots removed.
void write_converged(const Packing& packing, nlohmann::json record,
                     const PreparationFiles& files, bool keep_record) {
  write_state(packing, files.state.string());
  std::error_code ec;
  if (keep_record) {
    record["state"] = files.state.filename().string();
    write_text_atomic(files.record.string(), record.dump(2) + "\n");
  } else {
    fs::remove(files.record, ec);
  }
  fs::remove(files.slot(0), ec);
  fs::remove(files.slot(1), ec);
}

}  // namespace

RecordCheck check_record(const PreparationFiles& files, const nlohmann::json& params,
                         const PreparationOptions& options, bool refuse_other_parameters,
                         const std::string& label, bool quiet) {
  RecordCheck c;
  if (!fs::exists(files.record)) return c;
  const nlohmann::json old = read_json_file(files.record.string());
  if (!old.is_object())
    throw InputError(files.record.string() + ": not a preparation record (a JSON object "
                     "expected); delete it to start the preparation over");
  std::string why;
  nlohmann::json old_params;
  try {
    old_params = current_parameters(old);
  } catch (const std::exception& e) {  // a json type error or an unknown schema
    throw InputError(files.record.string() + ": " + e.what() +
                     "; delete it to start the preparation over");
  }
  if (old_params != params) {
    if (refuse_other_parameters)
      throw InputError(files.record.parent_path().string() +
                       " was prepared with other parameters (" + old_params.dump() +
                       " there, " + params.dump() + " now): use another --out");
    why = "other parameters";
  } else if (old.value("termination", nlohmann::json()) == "converged") {
    c.converged = fs::exists(files.state);
    if (c.converged) return c;
    why = files.state.string() + " is missing";
  } else {
    c.resume = resume_point(old, files, options, &why);
    if (c.resume) return c;
  }
  if (!quiet)
    std::fprintf(stderr, "%s: starting over: %s records a preparation that cannot be resumed "
                 "(%s)\n", label.c_str(), files.record.c_str(), why.c_str());
  return c;
}

bool adopt_recorded_phi0(const fs::path& record, PreparationOptions& options,
                         const std::string& label, bool quiet) {
  if (!fs::exists(record)) return false;
  const nlohmann::json old = read_json_file(record.string());
  if (!old.is_object() || !old.contains("parameters")) return false;
  const nlohmann::json& recorded = old.at("parameters").value("phi0", nlohmann::json());
  if (!recorded.is_number() || recorded.get<double>() == options.gas.solid_fraction) return false;
  if (!quiet)
    std::fprintf(stderr, "%s: %s records a gas at phi0 = %g; resuming with it (--phi0 %g "
                 "starts over)\n", label.c_str(), record.c_str(), recorded.get<double>(),
                 options.gas.solid_fraction);
  options.gas.solid_fraction = recorded.get<double>();
  return true;
}

PreparationResult run_recorded_preparation(const PreparationOptions& options,
                                           const nlohmann::json& params,
                                           const PreparationFiles& files,
                                           const PreparationResume* from,
                                           bool keep_converged_record,
                                           const std::string& label, bool quiet) {
  using clock = std::chrono::steady_clock;
  PreparationOptions prep = options;
  ProgressPrinter printer(quiet, label);
  prep.dem.progress = [&printer](const DemProgress& pr) { printer(pr); };
  prep.dem.progress_seconds = printer.interval_seconds();
  prep.dem.interrupted = interrupted;
  // The relaxations offer a copy every 2 s at most; one is written every
  // checkpoint_seconds of the whole preparation (each relaxation's own clock would
  // restart at every tap), and at every tap start.
  const double every = options.dem.checkpoint_seconds;
  prep.dem.checkpoint_seconds = std::min(every, 2.0);
  int next = 0;  // the slot the current record does not name
  auto save = [&](const Packing& packing, const nlohmann::json& record_base) {
    write_state(packing, files.slot(next).string());
    nlohmann::json j = record_base;
    j["state"] = files.slot(next).filename().string();
    write_text_atomic(files.record.string(), j.dump(2) + "\n");
    next = 1 - next;
  };
  auto last = clock::now();
  prep.checkpoint = [&](const PreparationResume& c) {
    const auto now = clock::now();
    if (c.stage.phase != PreparationStage::Phase::Start &&
        std::chrono::duration<double>(now - last).count() < every)
      return;
    last = now;
    save(c.packing, record_of(params, "running", "checkpoint", c.stage, c.steps, c.wall_seconds));
  };
  if (from) {
    if (!quiet)
      std::fprintf(stderr, "%s: resuming the preparation recorded in %s (tap %d, %s, %ld DEM steps done)\n",
                   label.c_str(), files.record.c_str(), from->stage.tap,
                   to_string(from->stage.phase).c_str(), from->steps);
    // Never overwrite the state being resumed before a newer one is on disk.
    const nlohmann::json old = read_json_file(files.record.string());
    if (old.value("state", "") == files.slot(0).filename().string()) next = 1;
  }
  const PreparationResult r = prepare(prep, from);
  nlohmann::json j = record_of(params, to_string(r.summary.termination), r.summary.message,
                               r.stage, r.summary.steps, r.summary.wall_seconds);
  j["report"] = to_json(analyze_state(r.packing, prep.pressure, {}, &r.summary.residual));
  if (r.summary.equilibrium()) {
    write_converged(r.packing, j, files, keep_converged_record);
  } else {
    save(r.packing, j);
    if (files.unfinished != files.slot(0) && files.unfinished != files.slot(1))
      write_state(r.packing, files.unfinished.string());
  }
  return r;
}

}  // namespace granpack::cli
