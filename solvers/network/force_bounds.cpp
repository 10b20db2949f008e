#include "network/force_bounds.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "model/errors.hpp"
#include "network/admissible_forces.hpp"

namespace granpack {

void ForceBoundsOptions::validate() const {
  backbone.validate();
  require_range("force_bounds.tolerance", tolerance, 0.0, 1e-2 * (1.0 + 1e-12), false);
  require_range("force_bounds.max_iterations", max_iterations, 1.0, 1e5 + 1e-9, true);
}

ForceBounds contact_force_bounds(const Packing& p, const ContactForces& f,
                                 const std::vector<int>& contacts, const ForceBoundsOptions& o) {
  o.validate();
  const auto t0 = std::chrono::steady_clock::now();
  // The contacts first: a network the set refuses would hide that the request was wrong.
  const Backbone backbone = find_backbone(p, f, o.backbone);
  for (int c : contacts)
    if (c < 0 || c >= static_cast<int>(f.size()) || !backbone.contact_active[c])
      throw InputError("force bounds: contact " + std::to_string(c) +
                       " is not a backbone contact of this state");
  AdmissibleForces set(p, f, o.backbone, "force bounds");
  const std::vector<int>& column = set.column();
  ForceBounds out;
  out.mean_force = set.mean_force();
  out.pressure = set.pressure();
  AdmissibleSolveOptions so;
  so.tolerance = o.tolerance;
  so.max_iterations = o.max_iterations;
  so.interrupted = o.interrupted;
  so.log = o.log;
  for (int c : contacts) {
    ContactForceBound cb;
    cb.contact = c;
    cb.actual = f.normal_force[c];
    bool solved = true;
    for (double sign : {1.0, -1.0}) {
      const AdmissibleSolution s = set.extremum(column[c], sign, so);
      if (s.interrupted) {
        out.interrupted = true;
        break;
      }
      solved = solved && s.solved;
      (sign > 0 ? cb.lower : cb.upper) = s.x[column[c]] * out.mean_force;
      // The dual bound is of min sign N: a lower bound of min N, minus an upper one of max N.
      (sign > 0 ? cb.lower_certified : cb.upper_certified) = sign * s.dual_bound * out.mean_force;
    }
    if (out.interrupted) break;  // this contact unfinished: not reported
    cb.solved = solved;
    out.bounds.push_back(cb);
    if (o.log) {
      char line[200];
      std::snprintf(line, sizeof line,
                    "force bounds: contact %d (%zu of %zu): N / <N> in [%.6f, %.6f], certified "
                    "[%.6f, %.6f]%s, %.1f s so far",
                    c, out.bounds.size(), contacts.size(), cb.lower / out.mean_force,
                    cb.upper / out.mean_force, cb.lower_certified / out.mean_force,
                    cb.upper_certified / out.mean_force, solved ? "" : " (not closed)",
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      o.log(line);
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::vector<int> spread_backbone_contacts(const Backbone& backbone, int count) {
  std::vector<int> rows;
  for (std::size_t c = 0; c < backbone.contact_active.size(); ++c)
    if (backbone.contact_active[c]) rows.push_back(static_cast<int>(c));
  std::vector<int> pick;
  const std::size_t k = std::min<std::size_t>(rows.size(), static_cast<std::size_t>(count));
  for (std::size_t q = 0; q < k; ++q) pick.push_back(rows[q * rows.size() / k]);
  return pick;
}

}  // namespace granpack
