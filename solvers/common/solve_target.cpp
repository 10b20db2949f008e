#include "common/solve_target.hpp"

#include <cmath>

#include "model/errors.hpp"

namespace granpack {

std::string to_string(IterationSource s) {
  switch (s) {
    case IterationSource::Dem: return "dem";
    case IterationSource::Newton: return "newton";
    case IterationSource::Lbfgs: return "lbfgs";
    case IterationSource::Fire: return "fire";
  }
  return "unknown";
}

void SolveTarget::validate() const {
  require_range("pressure", pressure, 0.0, INFINITY, false);
  criteria.validate();
}

}  // namespace granpack
