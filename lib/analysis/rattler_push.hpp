#pragma once
// Rattlers pushed against the backbone (paper section III.C: z^II(h), Figs. 8-9).
//
// The rattler-pushing rule (push_rattlers): each rattler, in increasing index order,
// "falls" quasistatically and without friction under a fictitious gravity along its own
// random unit direction g (uniform on the sphere, seeded), among all the other grains,
// which stay fixed (backbone grains, rattlers already placed, and rattlers not yet placed:
// inter-rattler contacts are possible, as in the paper). With C the set of touching
// obstacles (inflated spheres of radius R_i + R_j around their centres):
//   - the reactions lambda solve g = sum_C lambda_c n_c (least squares; n_c the unit
//     vector from the rattler to obstacle c); a contact with lambda_c < 0 is released;
//   - |C| = 3 with every lambda_c >= 0: stable position, stop;
//   - |C| = 0: straight line along g up to the first obstacle (exact ray-sphere);
//   - |C| = 1: slide on the sphere of that contact along the great circle towards g,
//     until another obstacle is met (exact circle-sphere) or the reaction vanishes (the
//     rattler reaches the "equator" and leaves the sphere);
//   - |C| = 2: slide on the circle where both spheres meet, downhill along g, until a third
//     obstacle is met (exact) or one reaction vanishes (found by bisection), then release.
// Every move keeps the existing contacts exactly and stops at the first new one, so no
// overlap is created; overlaps a rattler had before are kept, never increased. A rattler
// that has not settled after max_moves moves or max_travel of free flight stays where it
// is. After the first sweep over the rattlers, those left with fewer than 3 contacts (a
// rattler they rested on moved later) fall again in a new direction, up to `sweeps`
// sweeps; the ones still not stable with 3 contacts are counted in n_unsettled.
#include <cstdint>
#include <vector>

#include "analysis/backbone.hpp"
#include "model/option_fields.hpp"
#include "model/packing.hpp"

namespace granpack {

struct RattlerPushOptions {
  std::uint64_t seed = 1;  // of the random directions g
  int max_moves = 1000;    // per rattler. Range [1, 1e6].
  double max_travel = 5.0; // free-flight length per rattler, a. Range (0, 1e3].
  // Sweeps over the rattlers: after the first, those left with < 3 contacts (their
  // support was a rattler pushed later) fall again in a new direction. Range [1, 100].
  int sweeps = 3;

  template <class Self, class Visit>
  static void for_each_field(Self& o, Visit&& visit) {
    visit(FieldInfo("push_seed", "Seed of the random push directions of the rattlers")
              .grouped(kDistributions),
          o.seed);
    visit(FieldInfo("push_max_moves", "Moves per rattler").in(closed_range(1.0, 1e6)).programmatic(),
          o.max_moves);
    visit(FieldInfo("push_max_travel", "Free-flight length per rattler, in a")
              .in(open_closed_range(0.0, 1e3)).programmatic(),
          o.max_travel);
    visit(FieldInfo("push_sweeps", "Sweeps over the rattlers").in(closed_range(1.0, 100.0)).programmatic(),
          o.sweeps);
  }
  void validate() const;
};

struct RattlerPushResult {
  Packing packing;            // the input with the rattlers moved (velocities of moved
                              // grains zeroed, their contact history dropped)
  int n_rattlers = 0;
  int n_stable = 0;           // ended in a stable position (3 contacts, reactions >= 0)
  int n_unsettled = 0;        // move or travel budget exhausted, or degenerate rest
  int n_rattler_contacts = 0; // final contacts between two rattlers
  std::vector<int> contacts;  // per grain: final number of touching neighbours (gap <=
                              // 1e-9 a) for rattlers, -1 for backbone grains
  double max_overlap_increase = 0;  // largest overlap created, a (round-off only)
};

// is_rattler: per grain, 1 for the grains to push. Throws InputError on a size mismatch,
// invalid options, or a cell shorter than 4 (R_i + R_j)_max (the minimum image of the
// moves would be ambiguous).
RattlerPushResult push_rattlers(const Packing& packing, const std::vector<char>& is_rattler,
                                const RattlerPushOptions& options = {});
inline RattlerPushResult push_rattlers(const Packing& packing, const Backbone& backbone,
                                       const RattlerPushOptions& options = {}) {
  return push_rattlers(packing, backbone.is_rattler, options);
}

}  // namespace granpack
