#pragma once
// The native granpack state file: a versioned, keyword-labelled text format that stores a
// Packing exactly (every double is written as the shortest decimal that reads back to the
// same bits). Field by field description: docs/state-format.md.
//
//   granpack-state 1
//   cell.length 0.02 0.02 0.02            # L_1 L_2 L_3, m
//   cell.strain_rate 0 0 0                # eps_dot_alpha, 1/s
//   material.young 70000000000            # also poisson, friction, density, damping
//   pressure 10000                        # Pa
//   grains N
//   k radius x y z vx vy vz wx wy wz      # N lines, k = 0 .. N-1
//   contacts M
//   i j tx ty tz nx ny nz overlap         # M lines
//   end
//
// '#' starts a comment (to the end of the line); blank lines are ignored.
#include <istream>
#include <ostream>
#include <string>

#include "model/packing.hpp"

namespace granpack {

// The version this build writes and the only one it reads.
inline constexpr int kNativeStateVersion = 1;

// Writes `packing` in the native format. Throws InputError when the packing's arrays
// disagree in length (the file could not be read back). Does not check the stream.
void write_native_state(const Packing& packing, std::ostream& out);

// Reads a native state; `name` (normally the file name) prefixes error messages.
// Throws FileError "NAME:LINE: what" on any syntax error (bad version, wrong number of
// fields, non-numeric token, counts that disagree with the lines present, truncated file,
// contact rows out of range or repeated), and FileError "NAME: what" when the packing read
// fails Packing::validate().
Packing read_native_state(std::istream& in, const std::string& name);

}  // namespace granpack
