#pragma once
// LAMMPS data files (read_data / write_data) of sphere packings, `units si` and
// `atom_style sphere`: the way a LAMMPS user's packing comes into granpack and goes back.
//
//   TITLE LINE
//   N atoms
//   1 atom types
//   xlo xhi xlo xhi          (and ylo yhi, zlo zhi; "xy xz yz" must be 0 0 0)
//
//   Atoms # sphere
//
//   id type diameter density x y z [ix iy iz]      (N lines, SI: m, kg/m^3, m)
//
//   Velocities
//
//   id vx vy vz wx wy wz                            (m/s, rad/s)
//
// Written: ids 1..N in grain order, type 1, the title "granpack state: units = si,
// pressure = P, young = E, poisson = nu, friction = mu, damping = zeta, strain_rate = e1 e2
// e3" (LAMMPS ignores the title; granpack reads its material back from it), the cell as
// [0, L_a), and Velocities when some grain moves. LAMMPS velocities are lab-frame: written
// as u + e.x (u the fluctuating velocity, e the cell's strain rate, x the position in the
// cell), read back as v - e.x with the e of a granpack title, as v otherwise (a cell at
// rest). Numbers are the shortest decimals that read back bitwise.
//
// Read: the header keywords atoms, atom types, xlo xhi, ylo yhi, zlo zhi, xy xz yz (tilts
// must be 0: rectangular cells only); other counts (bonds, ellipsoids, ...) must be 0;
// sections Atoms (style sphere: a "# style" hint other than sphere is refused), Velocities,
// Masses and Pair Coeffs (skipped: the law is granpack's own). Grains are ordered by atom
// id; image flags are ignored and positions folded into the cell (origin xlo ylo zlo
// subtracted). granpack has one material: every atom's density must be the same (it
// becomes Material::density); atom types are ignored; Young's modulus, Poisson's ratio,
// friction and damping come from a granpack title, else keep the Material defaults (the
// paper's glass) for the command line to set. A title naming LAMMPS units other than si
// ("units = real", as LAMMPS's write_data puts it) is refused.
//
// A data file carries no contact history: a packing read from it has no contacts.
#include <istream>
#include <ostream>
#include <string>

#include "model/packing.hpp"

namespace granpack {

// Writes `packing` as a LAMMPS data file. Throws InputError when its arrays disagree in
// length. Does not check the stream.
void write_lammps_data(const Packing& packing, std::ostream& out);

// Reads a LAMMPS data file; `name` (normally the file name) prefixes error messages.
// Throws FileError "NAME:LINE: what" on malformed content (unknown or missing header
// keyword, tilted box, wrong field count, non-numeric token, repeated or missing atom id,
// unequal densities, unsupported atom style or section, truncated section) and FileError
// "NAME: what" when the packing fails Packing::validate().
Packing read_lammps_data(std::istream& in, const std::string& name);

}  // namespace granpack
