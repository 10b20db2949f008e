#pragma once
// The minimum-elastic-energy force network of a frozen contact network (DESIGN.md,
// solvers/network): among the admissible networks of admissible_forces.hpp (grain balance,
// the cell's pressure on each axis, N >= 0, |T| <= mu N), the one of least complementary
// elastic energy
//   W* = sum_c [ (3/5) k_c^{-2/3} N_c^{5/3} + |T_c|^2 / (2 K_T,c) ],   J,
// with
//   k_c = (2/3) E~ sqrt(R*_c)  (eq. 1, N = k h^{3/2}: W*_N = int h dN = (3/5) k^{-2/3} N^{5/3}),
//   K_T,c = alpha_T K_N(h_c) = alpha_T E~ sqrt(R*_c h_c), N/m, the tangential stiffness of
//           eq. 2 at the state's own overlap (the tangential law linearised about the state).
// The program is strictly convex, so the network is unique.
//
// What it means.
//   mu = 0: least complementary energy (Menabrea, Castigliano) picks, among the forces that
//     balance, the ones whose deflections h(N) = (N/k)^{2/3} come from a motion of the grains
//     and a strain of the cell: the elastic solution of a network that touches without force
//     before it is loaded. A packing's own overlaps are not of that kind: its network is
//     hyperstatic and its overlaps carry a misfit that no motion closes. The two networks
//     balance the same loads, so they differ by a self-stress, the one the misfit of the
//     contact geometry sets; an isostatic network leaves no room and they coincide.
//   mu > 0: a reference, not the packing's physics: the least energy if every contact were
//     a linear tangential spring frozen at the state's K_T,c, free of history, sliding only
//     on its cone by the rule of associated plasticity (under which a sliding contact would
//     also open by mu per unit of slip, which a Coulomb contact does not). The distance to
//     the state's forces mixes the misfit of the geometry with the tangential history.
//
// Objective in units of <N>^{5/3} k_ref^{-2/3} (k_ref of the first backbone contact), forces
// in <N>: weights (k_ref/k_c)^{2/3} on the normal terms and <N>^2 / (K_T,c W_unit) on the
// tangential ones, all O(1) for equal spheres.
#include <functional>
#include <vector>

#include "analysis/backbone.hpp"
#include "contact/static_forces.hpp"
#include "model/packing.hpp"
#include "model/vec.hpp"

namespace granpack {

struct MinEnergyForcesOptions {
  BackboneOptions backbone;         // which contacts and grains form the network
  double tolerance = 1e-10;         // Ipopt's tol. Range (0, 1e-2].
  int max_iterations = 1000;        // Range [1, 1e5].
  double sliding_tolerance = 1e-6;  // |T| >= (1 - this) mu N counts as sliding. Range [0, 1).
  // Checked at every Ipopt iteration: true stops the solve (MinEnergyForces::interrupted).
  std::function<bool()> interrupted;
  void validate() const;
};

struct MinEnergyForces {
  std::vector<int> contact;      // the backbone's ContactForces rows
  std::vector<double> normal;    // N of the minimum-energy network, per row of `contact`, N
  std::vector<Vec3> tangential;  // T, N (zero when mu = 0)
  double energy = 0.0;           // W* of the network, J
  double actual_energy = 0.0;    // W* of the state's own forces (>= energy), J
  double mean_force = 0.0;       // <N> over the backbone, N
  double pressure = 0.0;         // P imposed, Pa (admissible_forces.hpp)
  // Distance to the state's forces, in <N>, over the backbone contacts:
  double mean_abs_difference = 0.0;         // <|N* - N|>
  double rms_difference = 0.0;              // sqrt <(N* - N)^2>
  double max_abs_difference = 0.0;          // max |N* - N|
  double mean_tangential_difference = 0.0;  // <|T* - T|>
  int sliding = 0;                          // contacts of the network at the Coulomb limit
  int actual_sliding = 0;                   // the state's contacts at the limit
  double equality_residual = 0.0;           // of the network, in <N> (and relative to P)
  bool solved = false;                      // Ipopt converged
  bool interrupted = false;                 // stopped by the options' interrupted
  int iterations = 0;
  double seconds = 0.0;
};

// Throws InputError on invalid options, an empty backbone, a network with more equations
// than force unknowns, or a build without Ipopt or SuiteSparse.
MinEnergyForces min_energy_forces(const Packing& packing, const ContactForces& forces,
                                  const MinEnergyForcesOptions& options = {});

}  // namespace granpack
