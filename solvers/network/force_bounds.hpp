#pragma once
// Bounds of a contact force over the admissible force networks of a frozen contact network
// (the rigid limit; DESIGN.md, solvers/network): the set of admissible_forces.hpp (grain
// balance, the cell's pressure on each axis, N >= 0, |T| <= mu N). It holds the state's own
// forces. The three pressure rows fix three of the h self-stresses (rigidity.hpp): with no
// freedom left the set is a point, and the wider the range of a contact's N over it, the
// less the geometry decides that force.
// Each bound is an Ipopt solve (interior point, MUMPS): min and max of N_c, forces scaled
// by <N>, from the state's forces. Each comes with a certificate: weak duality turns
// Ipopt's multipliers into a bound on the other side (admissible_forces.cpp), valid whatever
// Ipopt did, so the min lies in [lower_certified, lower] and the max in [upper,
// upper_certified] (`lower`, `upper`: the best admissible network Ipopt found, to 1e-7 <N>).
// Until the two sides meet (to 1e-5 <N>) the cone's forms are tried in turn
// (admissible_forces.cpp): on D n = 150, 24 contacts, all 48 bounds close (2026-12-21); a
// few contacts stay open (docs/analysis.md), reported as such.
#include <functional>
#include <string>
#include <vector>

#include "analysis/backbone.hpp"
#include "contact/static_forces.hpp"
#include "model/packing.hpp"

namespace granpack {

struct ForceBoundsOptions {
  BackboneOptions backbone;
  double tolerance = 1e-8;   // Ipopt's tol (its scaled error measure). Range (0, 1e-2].
  int max_iterations = 500;  // per solve. Range [1, 1e5].
  // Checked at every Ipopt iteration: true stops the bounds where they are
  // (ForceBounds::interrupted; the bounds finished before are kept).
  std::function<bool()> interrupted;
  // One line per contact bounded, and one per Ipopt attempt (admissible_forces.hpp);
  // empty: none.
  std::function<void(const std::string&)> log;
  void validate() const;
};

struct ContactForceBound {
  int contact = -1;              // row of ContactForces
  double actual = 0.0;           // the state's N, N
  double lower = 0.0;            // min N over the admissible set, N
  double upper = 0.0;            // max N, N
  double lower_certified = 0.0;  // <= min N (weak duality), N
  double upper_certified = 0.0;  // >= max N, N
  bool solved = false;           // both solves converged
};

struct ForceBounds {
  std::vector<ContactForceBound> bounds;
  double mean_force = 0.0;  // <N> over the backbone contacts, N
  double pressure = 0.0;    // P imposed, Pa: (1/(3 Omega)) sum N |r| over the backbone
  double seconds = 0.0;
  bool interrupted = false;  // stopped by ForceBoundsOptions::interrupted: fewer bounds
};

// Bounds of N for the given rows of `forces` (each must be a backbone contact). P is the
// pressure of the backbone's own normal forces. Throws InputError on invalid options,
// a row that is not a backbone contact, or a build without Ipopt.
ForceBounds contact_force_bounds(const Packing& packing, const ContactForces& forces,
                                 const std::vector<int>& contacts,
                                 const ForceBoundsOptions& options = {});

// `count` backbone contacts (rows of ContactForces with backbone.contact_active) spread
// evenly over the contact list: the q-th is the (q m / count)-th of the m backbone rows
// (analyze --force-bounds K). All of them when count >= m.
std::vector<int> spread_backbone_contacts(const Backbone& backbone, int count);

}  // namespace granpack
