#pragma once
// Initial disordered states: a "granular gas" of non-overlapping grains placed by random
// sequential addition in a cubic periodic cell. RSA jams near Phi = 0.38 in 3D, so the gas
// starts at Phi = 0.35 by default; the compression (protocols A-D) takes it through
// Phi = 0.45 and on to the jammed state.
#include <cstdint>

#include "model/packing.hpp"

namespace granpack {

struct GasOptions {
  int n = 1000;
  double diameter = 1e-3;            // m
  double polydispersity = 0.0;       // radii uniform in R (1 +- this), 0: equal spheres
  double solid_fraction = 0.35;      // must stay below the RSA limit (~0.38)
  std::uint64_t seed = 1;
  Material material;
  void validate() const;
};

// Throws InputError if a grain cannot be placed (solid fraction too high).
Packing make_granular_gas(const GasOptions& options);

}  // namespace granpack
