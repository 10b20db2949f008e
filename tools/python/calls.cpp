#include "calls.hpp"

namespace granpack::python {

void take_relax(Keywords& k, RelaxCall& c) {
  RelaxOptions& o = c.relax;
  k.fields(c).fields(o).fields(o.dem.criteria).fields(o.dem);
  k.fields(o.newton).fields(o.automatic).fields(o.minimize);
  k.fields(c.strained, {"strain_xx", "strain_yy", "strain_zz", "strain_tol"});
}

void take_prepare(Keywords& k, PrepareCall& c) {
  PreparationOptions& p = c.prep;
  k.fields(p).fields(p.dem.criteria).fields(p.dem, {"imax", "imax_contraction"});
}

void take_cycle(Keywords& k, CycleCall& c) {
  CycleOptions& o = c.run.cycle;
  k.fields(o).fields(o.newton).fields(o.automatic).fields(o.minimize);
  k.fields(o.dem.criteria).fields(o.dem, {"imax", "imax_contraction"}).fields(c.run);
  k.fields(c).fields(c.moduli_options, {"eigenvalues", "eigen_tolerance", "rattler_threshold"});
}

void take_analyze(Keywords& k, AnalyzeCall& c) {
  k.fields(c).fields(c.analysis.criteria).fields(c.analysis.backbone);
  k.fields(c.pf_options).fields(c.gr_options, {"gr_phi0"}).fields(c.zh_options, {"zh_phi0"});
  k.fields(c.push).fields(c.bonds);
}

void take_push(Keywords& k, PushCall& c) { k.fields(c.backbone).fields(c.push); }

void take_moduli(Keywords& k, ModuliCall& c) { k.fields(c.moduli); }

}  // namespace granpack::python
