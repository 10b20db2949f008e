#pragma once
// LAMMPS dump files (dump custom, the text format OVITO and read_dump take) of sphere
// packings, LAMMPS units si:
//
//   ITEM: TIMESTEP
//   0
//   ITEM: NUMBER OF ATOMS
//   N
//   ITEM: BOX BOUNDS pp pp pp
//   0 Lx
//   0 Ly
//   0 Lz
//   ITEM: ATOMS id type x y z radius mass vx vy vz omegax omegay omegaz
//   ...                                                     (N lines)
//
// Written: one frame, timestep 0, as above; velocities are lab-frame (u + e.x). Numbers
// read back bitwise, the density to round-off (through the mass). A dump has no place for the pressure, the elastic constants, the
// friction or the strain rate (they are not written: use the native format, or a data
// file, to keep them); the density travels as the mass column.
//
// Read: the last frame of the file (a dump of a whole run gives its final state). Columns
// by name: id, positions as x y z, xu yu zu (unwrapped) or xs ys zs / xsu ysu zsu (scaled),
// radius or diameter (required: add `radius` to the dump custom line), and when present
// mass (gives the density: one material, so every grain's must agree), vx vy vz and
// omegax omegay omegaz; other columns are ignored. BOX BOUNDS must be periodic ("pp pp pp")
// and not tilted. ITEM: UNITS (dump_modify units yes), when present, must be si; ITEM: TIME
// is skipped. The pressure and the rest of the material keep their defaults, for the
// command line to set.
//
// A dump carries no contact history: a packing read from it has no contacts.
#include <istream>
#include <ostream>
#include <string>

#include "model/packing.hpp"

namespace granpack {

// Writes `packing` as a one-frame LAMMPS dump. Throws InputError when its arrays disagree
// in length. Does not check the stream.
void write_lammps_dump(const Packing& packing, std::ostream& out);

// Reads the last frame of a LAMMPS dump; `name` prefixes error messages. Throws FileError
// "NAME:LINE: what" on malformed content (unknown ITEM, missing column, non-periodic or
// tilted box, wrong field count, non-numeric token, repeated atom id, unequal densities,
// units other than si, truncated frame) and FileError "NAME: what" when the packing fails
// Packing::validate().
Packing read_lammps_dump(std::istream& in, const std::string& name);

}  // namespace granpack
