#include "calls.hpp"

namespace granpack::python {

void take_relax(Keywords& k, RelaxCall& c) {
  RelaxOptions& o = c.relax;
  k.fields(c).fields(o).fields(o.dem.criteria).fields(o.dem);
  k.fields(o.newton).fields(o.automatic).fields(o.minimize);
}

void take_prepare(Keywords& k, PrepareCall& c) {
  PreparationOptions& p = c.prep;
  k.fields(p).fields(p.dem.criteria).fields(p.dem, {"imax", "imax_contraction"});
}

void take_cycle(Keywords& k, CycleCall& c) {
  CycleOptions& o = c.run.cycle;
  k.fields(o).fields(o.newton).fields(o.automatic).fields(o.minimize);
  k.fields(o.dem.criteria).fields(o.dem, {"imax", "imax_contraction"}).fields(c.run);
}

void take_analyze(Keywords& k, AnalyzeCall& c) { k.fields(c).fields(c.analysis.criteria); }

}  // namespace granpack::python
