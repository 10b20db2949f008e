#pragma once
// A periodic packing repeated K x K x K times: the cell of lengths K L_alpha holding K^3
// copies of every grain, with the contact history carried to the copies of each contact.
#include "model/packing.hpp"

namespace granpack {

// Copy c = (c_x, c_y, c_z), c_alpha in [0, K), of grain k becomes grain k + n (c_x + K c_y
// + K^2 c_z), at x_k + c∘L, with the velocities of k. Contact (i, j), which touches across
// the image shift s = round((x_i + r_ij − x_j) / L) of the minimum-image separation r_ij,
// becomes the K^3 contacts (i in c, j in (c + s) mod K): in a cell K times longer the same
// pair touches once, through that image. Rows are kept with i < j (T and the normal change
// sign with the order, since both point from i to j). Φ, z, the stress and every contact
// force are those of the input. The sub-ulp position parts (position_fine) are dropped:
// x_k + c L_alpha is rounded anew.
// Throws InputError unless 1 <= k <= 64 and the input is a valid packing.
Packing tile_packing(const Packing& packing, int k);

}  // namespace granpack
