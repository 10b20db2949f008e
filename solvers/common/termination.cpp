#include "common/termination.hpp"

namespace granpack {

std::string to_string(Termination t) {
  switch (t) {
    case Termination::Converged: return "converged";
    case Termination::NoConvergence: return "no_convergence";
    case Termination::Interrupted: return "interrupted";
    case Termination::NumericalFailure: return "numerical_failure";
  }
  return "unknown";
}

}  // namespace granpack
