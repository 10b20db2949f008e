#pragma once
// The unknowns of the quasistatic problem of a contact network (network_model.hpp): which
// grains move, which one is pinned, which rattlers are moved out of contact. Newton calls
// it whenever the contact set changes; the stiffness of the backbone (backbone_stiffness.hpp)
// uses the same choice.
//   - rattlers: grains outside the backbone (find_backbone, every touching contact counted,
//     or those above backbone_threshold <N>) are no unknowns; a "rattler" that carries more
//     than rattler_load <N> (NewtonOptions::rattler_load) stays one;
//   - rigid-body modes: the translations are removed by pinning the displacement of the
//     active grain with the most contacts (the net internal force vanishes identically, so
//     its balance follows from the others'); the cell has no rotation (diagonal cell).
#include <vector>

#include "contact/static_forces.hpp"
#include "model/packing.hpp"
#include "quasistatic/network_model.hpp"

namespace granpack {

struct Unknowns {
  std::vector<char> active;  // per grain: 1 when its displacement (and rotation) is unknown
  std::vector<int> degree;   // per grain: touching contacts
  int pinned = -1;           // the active grain whose translations are fixed; -1: none
  int rattlers = 0;          // grains left out (backbone rattlers less those kept active)
};

// backbone_threshold: a contact counts when N > threshold <N> (0: every touching one);
// rattler_load: a grain the count calls a rattler stays active when one of its contacts
// carries more than this fraction of <N> (with a threshold, a grain only the threshold's
// cascade makes a rattler is kept when one of its contacts exceeds the threshold itself).
Unknowns select_unknowns(const ContactForces& contacts, int n, double friction,
                         double backbone_threshold, double rattler_load);

// Moves every inactive grain that still touches another out of contact, `margin` (m)
// beyond it (NetworkModel::free_grain). A caged grain that cannot be freed becomes an
// unknown again (nothing else would balance its contacts) and leaves the rattler count.
// Returns true when some grain moved.
bool free_rattlers(NetworkModel& model, Packing& packing, Unknowns& unknowns, double margin);

}  // namespace granpack
