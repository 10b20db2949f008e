#pragma once
// What the GMRES preconditioner of a frictional network factorises (its symmetric part).
// A sliding contact's tangent couples T to the normal displacement: dT = mu dN t^
// (t^ = T_tr / |T_tr|, dN = -K_N n . dr); in the plane (n, t^) of its relative displacement
// the contact's block is [[K_N, 0], [mu K_N, 0]], whose symmetric part has an eigenvalue
// ~ -(mu/2)^2 K_N < 0, so that sym(K~) of a network with many sliding contacts is
// indefinite (CHOLMOD needs a shift) and a poor preconditioner.
//   Stiffness:  K~ itself (`--preconditioner sym`).
//   SlipFree:   K~ without the sliding contacts' mu K_N t^ n^T: per contact [[K_N, 0], [0, 0]]
//               (the symmetric tangent of an associated slip rule). The default: 37-51 %
//               fewer factorisations than Stiffness over whole cycles (docs/performance.md).
//   Completed:  K~ plus (mu/2)^2 K_N t^ t^T on each sliding contact's relative displacement,
//               so that its symmetric part is K_N (n + (mu/2) t^)(n + (mu/2) t^)^T >= 0:
//               the least stiffness along t^ that makes the block positive semidefinite.
#include <string>

namespace granpack {

enum class PreconditionerMatrix { Stiffness, SlipFree, Completed };

// The command-line names: "sym", "slip-free", "completed".
PreconditionerMatrix preconditioner_from_string(const std::string& s);  // throws InputError
std::string to_string(PreconditionerMatrix m);

}  // namespace granpack
