#include "shared_options.hpp"

#include "field_options.hpp"

#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "protocol/result_json.hpp"

namespace granpack::cli {

void add_dem_options(CLI::App* sub, DemOptions& dem, double default_imax,
                     const std::vector<std::string>& skip) {
  dem.inertia_max = default_imax;
  add_fields(sub, dem.criteria);
  add_fields(sub, dem, skip);
}

void add_quasistatic_options(CLI::App* sub, NewtonOptions& newton, AutoOptions& automatic,
                             MinimizeOptions& minimize) {
  add_fields(sub, newton);
  add_fields(sub, automatic);
  add_fields(sub, minimize);
}

void share_newton_target(const NewtonOptions& newton, MinimizeOptions& minimize) {
  minimize.tol_force = newton.tol_force;
}

std::vector<std::string> quasistatic_words(const NewtonOptions& n, const AutoOptions& a,
                                           const MinimizeOptions& m) {
  std::vector<std::string> w = field_words(n);
  const auto wa = field_words(a), wm = field_words(m);
  w.insert(w.end(), wa.begin(), wa.end());
  w.insert(w.end(), wm.begin(), wm.end());
  return w;
}

void add_checkpoint_option(CLI::App* sub, DemOptions& dem) {
  sub->add_option("--checkpoint-seconds", dem.checkpoint_seconds,
                  "Wall time between checkpoints of the preparation (its state and record, "
                  "from which the same command run again resumes after a crash or a kill)")
      ->capture_default_str()->check(CLI::PositiveNumber);
}

void print_result(const StateReport& report, const DemSummary* s, bool json,
                  double wall_seconds) {
  if (json) {
    const nlohmann::json j = dem_result_json(report, s, wall_seconds);
    std::cout << j.dump(2) << std::endl;
    return;
  }
  std::cout << format_report(report);
  if (s) {
    std::printf("solver: %s (%s), %ld DEM steps, %ld list rebuilds, simulated time %.4g "
                "sqrt(m/(aP))\n",
                to_string(s->termination).c_str(), s->message.c_str(), s->steps, s->rebuilds,
                s->simulated_time);
  }
  std::printf("wall time: %.3f s\n", wall_seconds);
}

}  // namespace granpack::cli
