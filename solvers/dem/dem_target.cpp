// DEM towards a SolveTarget: the shared vocabulary of the back-ends mapped onto
// DemOptions (dem_solver.hpp).
#include "dem/dem_solver.hpp"

namespace granpack {

IterationSummary iteration_summary(const DemProgress& progress) {
  IterationSummary s;
  s.source = IterationSource::Dem;
  s.iteration = progress.step;
  s.residual = progress.residual;
  s.time = progress.time;
  s.mean_stress = progress.mean_stress;
  s.solid_fraction = progress.solid_fraction;
  s.coordination = progress.coordination;
  return s;
}

DemOptions towards(const DemOptions& options, const SolveTarget& target) {
  DemOptions o = options;
  o.pressure = target.pressure;
  o.criteria = target.criteria;
  if (target.interrupted) o.interrupted = target.interrupted;
  if (target.on_iteration) {
    o.progress = [own = options.progress, report = target.on_iteration](const DemProgress& p) {
      if (own) own(p);
      report(iteration_summary(p));
    };
  }
  return o;
}

DemSummary run_dem(Packing& packing, const DemOptions& options, const SolveTarget& target) {
  DemSolver dem(towards(options, target));
  return dem.run(packing);
}

}  // namespace granpack
