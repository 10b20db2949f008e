#include "dem/dem_options.hpp"

#include <cmath>

#include "model/errors.hpp"

namespace granpack {

void DemOptions::validate() const {
  require_range("pressure", pressure, 0.0, INFINITY, false);
  criteria.validate();
  check_fields(*this, "DemOptions");
  for (int a = 0; a < 3; ++a)
    require_range("strain_target", strain_target[a], -0.1, 0.1, false);
  require_range("progress_seconds", progress_seconds, 0.0, INFINITY, false);
  require_range("checkpoint_seconds", checkpoint_seconds, 0.0, INFINITY, false);
}

}  // namespace granpack
