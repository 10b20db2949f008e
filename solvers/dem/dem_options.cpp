#include "dem/dem_options.hpp"

#include <cmath>

#include "model/errors.hpp"

namespace granpack {

void DemOptions::validate() const {
  require_range("pressure", pressure, 0.0, INFINITY, false);
  criteria.validate();
  require_range("inertia_max", inertia_max, 0.0, 1.0, false);
  require_range("inertia_max_contraction", inertia_max_contraction, 0.0, 1.0, true);
  require_range("max_steps", static_cast<double>(max_steps), 0.0, INFINITY, true);
  require_range("time_step_fraction", time_step_fraction, 0.0, 0.5, false);
  require_range("skin", skin, 0.0, 1.0, false);
  require_range("cell_mass_factor", cell_mass_factor, 0.0, INFINITY, false);
  require_range("cell_damping", cell_damping, 0.0, INFINITY, true);
  require_range("check_interval", check_interval, 1.0, 1e6, true);
  require_range("threads", threads, 0.0, 1024.0 + 1e-9, true);
  require_range("progress_seconds", progress_seconds, 0.0, INFINITY, false);
  require_range("checkpoint_seconds", checkpoint_seconds, 0.0, INFINITY, false);
}

}  // namespace granpack
