#include "quasistatic/unknowns.hpp"

#include <algorithm>

#include "analysis/backbone.hpp"

namespace granpack {

Unknowns select_unknowns(const ContactForces& cf, int n, double friction,
                         double backbone_threshold, double rattler_load) {
  BackboneOptions bo;
  bo.relative_threshold = backbone_threshold;
  const Backbone bb = find_backbone(cf, n, friction, bo);
  // With a threshold, the backbone of every touching contact too: a grain that only the
  // threshold's cascade makes a rattler (its weak contacts left out, its neighbours then
  // too few) may still carry up to rattler_load <N>; freeing it would throw that load on
  // its neighbours. It is freed only if it is weak itself.
  Backbone every;
  if (backbone_threshold > 0.0) {
    BackboneOptions all = bo;
    all.relative_threshold = 0.0;
    every = find_backbone(cf, n, friction, all);
  }
  Unknowns u;
  u.active.assign(n, 0);
  u.degree.assign(n, 0);
  std::vector<double> load(n, 0.0);  // largest normal force on each grain, N
  double mean_force = 0.0;
  for (std::size_t c = 0; c < cf.size(); ++c) {
    ++u.degree[cf.i[c]];
    ++u.degree[cf.j[c]];
    load[cf.i[c]] = std::max(load[cf.i[c]], cf.normal_force[c]);
    load[cf.j[c]] = std::max(load[cf.j[c]], cf.normal_force[c]);
    mean_force += cf.normal_force[c];
  }
  if (!cf.i.empty()) mean_force /= static_cast<double>(cf.i.size());
  int kept = 0;
  for (int k = 0; k < n; ++k) {
    u.active[k] = !bb.is_rattler[k];
    const bool weak_only = backbone_threshold > 0.0 && !every.is_rattler[k];
    const double free_limit = weak_only ? backbone_threshold : rattler_load;
    if (!u.active[k] && load[k] > free_limit * mean_force) {
      u.active[k] = 1;  // a loaded "rattler": kept as an unknown
      ++kept;
    }
    if (u.active[k] && (u.pinned < 0 || u.degree[k] > u.degree[u.pinned])) u.pinned = k;
  }
  u.rattlers = bb.n_rattlers - kept;
  return u;
}

bool free_rattlers(NetworkModel& model, Packing& packing, Unknowns& u, double margin) {
  bool moved = false;
  for (int k = 0; k < packing.size(); ++k)
    if (!u.active[k] && u.degree[k] > 0) {
      if (model.free_grain(packing, k, margin)) {
        moved = true;
      } else {
        u.active[k] = 1;
        --u.rattlers;
      }
    }
  return moved;
}

}  // namespace granpack
