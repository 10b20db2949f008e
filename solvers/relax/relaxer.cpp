#include "relax/relaxer.hpp"

#include "dem/dem_solver.hpp"
#include "model/errors.hpp"

namespace granpack {

SolverKind solver_kind_from_string(const std::string& s) {
  if (s == "dem") return SolverKind::Dem;
  if (s == "newton") return SolverKind::Newton;
  if (s == "auto") return SolverKind::Auto;
  if (s == "lbfgs") return SolverKind::Lbfgs;
  if (s == "fire") return SolverKind::Fire;
  throw InputError("solver = '" + s + "': must be one of dem, newton, auto, lbfgs, fire");
}

std::string to_string(SolverKind k) {
  switch (k) {
    case SolverKind::Dem: return "dem";
    case SolverKind::Newton: return "newton";
    case SolverKind::Auto: return "auto";
    case SolverKind::Lbfgs: return "lbfgs";
    case SolverKind::Fire: return "fire";
  }
  return "?";
}

void RelaxOptions::validate() const { dem.validate(); }

RelaxSummary relax(Packing& packing, const RelaxOptions& o) {
  o.validate();
  RelaxSummary r;
  r.solver = o.solver;
  switch (o.solver) {
    case SolverKind::Dem: {
      DemSolver dem(o.dem);
      const DemSummary s = dem.run(packing);
      r.termination = s.termination;
      r.message = s.message;
      r.residual = s.residual;
      r.dem_steps = s.steps;
      r.wall_seconds = s.wall_seconds;
      return r;
    }
    default:
      throw InputError("solver '" + to_string(o.solver) + "' is not available yet; use dem");
  }
}

}  // namespace granpack
