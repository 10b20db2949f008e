#pragma once
// The shared vocabulary of every solver (STYLE.md 14, after Ceres's types.h): how a run
// ended. DEM, Newton, the minimisers, relax and the cycle all report it.
#include <string>

namespace granpack {

enum class Termination { Converged, NoConvergence, Interrupted, NumericalFailure };
std::string to_string(Termination t);

}  // namespace granpack
