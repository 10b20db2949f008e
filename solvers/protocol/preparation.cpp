#include "protocol/preparation.hpp"

#include "dem/dem_solver.hpp"
#include "model/errors.hpp"

namespace granpack {

Protocol protocol_from_string(const std::string& s) {
  if (s == "A" || s == "a") return Protocol::A;
  if (s == "B" || s == "b") return Protocol::B;
  if (s == "C" || s == "c") return Protocol::C;
  if (s == "D" || s == "d") return Protocol::D;
  throw InputError("protocol = '" + s + "': must be one of A, B, C, D");
}

std::string to_string(Protocol p) {
  switch (p) {
    case Protocol::A: return "A";
    case Protocol::B: return "B";
    case Protocol::C: return "C";
    case Protocol::D: return "D";
  }
  return "?";
}

void PreparationOptions::validate() const {
  gas.validate();
  require_range("pressure", pressure, 0.0, INFINITY, false);
  require_range("inertia_max", inertia_max, 0.0, 1.0, false);
  if (protocol == Protocol::B || protocol == Protocol::C)
    throw InputError("protocol " + to_string(protocol) +
                     " is not implemented yet; use A or D (B and C come with the cycle study)");
}

PreparationResult prepare(const PreparationOptions& o) {
  o.validate();
  GasOptions gas = o.gas;
  if (o.protocol == Protocol::A) gas.material.friction = 0.0;  // D keeps the material mu (0.3)
  PreparationResult r{make_granular_gas(gas), {}};
  DemOptions dem = o.dem;
  dem.pressure = o.pressure;
  dem.inertia_max = o.inertia_max;
  DemSolver solver(dem);
  r.summary = solver.run(r.packing);
  return r;
}

}  // namespace granpack
