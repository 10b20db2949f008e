#pragma once
// The tangential law of eq. (2) for many touching contacts at once, held one array per
// quantity (the DEM's touching pairs): the transport of T with the pair's rotation and
// twist, the unloading scale, the elastic trial and the Coulomb return of tangential_step
// (hertz_mindlin.hpp) written without branches, so that the compiler evaluates several
// contacts per instruction (square roots, divisions and the Coulomb test included). The
// same operations in the same order as tangential_step: the same values (an exact zero
// may change its sign). The rare contacts that tangential_step takes through another
// formula (a twist of 1e-3 rad or more in one step, a T far from the new tangent plane)
// are then redone by tangential_step itself.
#include <cstddef>

#include "contact/hertz_mindlin.hpp"

namespace granpack {

// The arrays of one batch of contacts, indexed [begin, begin + count) (see tangential_pass).
// None may overlap another, except that the output T may not be the input T either.
struct TangentialArrays {
  // The contact now: unit normal n (i -> j), overlap h (m), K_N (N/m), elastic N (N), R* (m),
  // velocity of j's contact point relative to i's (m/s) and twist rate about n (rad/s).
  const double *nx, *ny, *nz, *overlap, *k_normal, *normal_force, *eff_radius;
  const double *vx, *vy, *vz, *twist_rate;
  // The history of the last step: T (N), unit normal, overlap (m; <= 0 for a new contact).
  const double *tx_old, *ty_old, *tz_old, *nx_old, *ny_old, *nz_old, *overlap_old;
  // Out: T now (N) and vn = v . n (m/s, > 0 when separating; the normal damping's rate).
  double *tx, *ty, *tz, *vn;
  // Scratch: 1 where tangential_step must redo the contact, else 0.
  double* redo;
};

// tangential_step (hertz_mindlin.hpp) over time step dt (s) for the contacts [begin,
// begin + count) of `a`, with the material's constants of `law` (R* per contact from
// a.eff_radius). Returns how many contacts tangential_step redid.
std::size_t tangential_pass(const PairParams& law, double dt, const TangentialArrays& a,
                            std::size_t begin, std::size_t count);

}  // namespace granpack
