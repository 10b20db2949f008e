#pragma once
// Preparation procedures of paper I, recalled in section II.D of the paper:
//   A  compression of a granular gas with mu = 0 (lubricated assembly: RCP, z* ~ 6)
//   B  the same with mu0 = 0.02                                  (later issue)
//   C  "vibration" procedure                                     (later issue)
//   D  compression of a granular gas with mu = 0.3 (loose, z* ~ 4.5)
// The gas is compressed by the stress-controlled cell at the target pressure, its strain
// rate bounded by inertia_max, until the paper's equilibrium criteria hold. The state
// keeps the friction coefficient it was assembled with; quasistatic steps (relax --mu,
// cycle) set the final mu = 0.3.
#include <string>

#include "dem/dem_options.hpp"
#include "model/packing.hpp"
#include "protocol/granular_gas.hpp"

namespace granpack {

enum class Protocol { A, B, C, D };
Protocol protocol_from_string(const std::string& s);  // throws InputError
std::string to_string(Protocol p);

struct PreparationOptions {
  Protocol protocol = Protocol::A;
  GasOptions gas;        // n, seed, diameter, material (friction is set by the protocol)
  double pressure = 1e4; // Pa (paper: 10 kPa for A and C, 1 kPa for B and D)
  // Bound on I while the gas is compressed; the final approach to equilibrium is under
  // the same bound. Fast enough for mu = 0 to reach RCP (paper I).
  double inertia_max = 1e-2;
  DemOptions dem;        // criteria, step budget, progress; pressure/inertia set from above
  void validate() const;
};

struct PreparationResult {
  Packing packing;
  DemSummary summary;
};

PreparationResult prepare(const PreparationOptions& options);

}  // namespace granpack
