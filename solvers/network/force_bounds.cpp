#include "network/force_bounds.hpp"

#include <chrono>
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
  for (int c : contacts) {
    ContactForceBound cb;
    cb.contact = c;
    cb.actual = f.normal_force[c];
    bool solved = true;
    for (double sign : {1.0, -1.0}) {
      const AdmissibleSolution s = set.extremum(column[c], sign, so);
      solved = solved && s.solved;
      (sign > 0 ? cb.lower : cb.upper) = s.x[column[c]] * out.mean_force;
      // The dual bound is of min sign N: a lower bound of min N, minus an upper one of max N.
      (sign > 0 ? cb.lower_certified : cb.upper_certified) = sign * s.dual_bound * out.mean_force;
    }
    cb.solved = solved;
    out.bounds.push_back(cb);
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace granpack
