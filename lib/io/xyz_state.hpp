#pragma once
// Extended XYZ (the libAtoms / ASE / OVITO dialect) for packings, one frame per file:
//
//   N
//   Lattice="Lx 0 0 0 Ly 0 0 0 Lz" Properties=species:S:1:pos:R:3:radius:R:1 pbc="T T T" ...
//   G x y z r                                   (N lines, SI units: m)
//
// Written: species G, pos, radius, plus velo:R:3 (m/s) when some velocity is nonzero and
// omega:R:3 (rad/s) when some angular velocity is nonzero; on line 2 also
// strain_rate="e1 e2 e3" (1/s), pressure= (Pa) and the material as young= poisson=
// friction= density= damping=. Numbers are the shortest decimals that read back bitwise,
// so granpack's own files round-trip exactly.
//
// Read: Properties columns in any order, names matched case-insensitively; pos:R:3 and
// radius:R:1 required, velo:R:3 and omega:R:3 used when present, other columns ignored.
// Lattice is required and must be diagonal (rectangular cells only). Absent keys keep the
// Cell / Material / Packing defaults; unknown keys are ignored. Origin="ox oy oz" is
// subtracted; positions outside [0, L) are folded into the cell. pbc, when given, must be
// all true.
//
// XYZ carries no contact history: a packing read from it has no contacts.
#include <istream>
#include <ostream>
#include <string>

#include "model/packing.hpp"

namespace granpack {

// Writes `packing` as one extended-XYZ frame. Throws InputError when the packing's arrays
// disagree in length. Does not check the stream.
void write_xyz_state(const Packing& packing, std::ostream& out);

// Reads one extended-XYZ frame; `name` (normally the file name) prefixes error messages.
// Throws FileError "NAME:LINE: what" on syntax errors (non-integer count, malformed line 2,
// missing or mistyped pos / radius, non-diagonal Lattice, wrong number of fields,
// non-numeric token, truncated file, more than one frame) and FileError "NAME: what" when
// the packing read fails Packing::validate().
Packing read_xyz_state(std::istream& in, const std::string& name);

}  // namespace granpack
