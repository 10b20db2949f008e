#include "quasistatic/backbone_stiffness.hpp"

#include "quasistatic/unknowns.hpp"

namespace granpack {

int prepare_backbone(NetworkModel& model, const Packing& packing, double backbone_threshold) {
  model.begin_increment(packing);
  model.evaluate(packing, false);
  // rattler_load infinite: every rattler of the count is left out, loaded or not (nothing
  // is moved here, so a loaded one would only make K singular if kept).
  const Unknowns u = select_unknowns(model.contact_forces(), packing.size(),
                                     packing.material.friction, backbone_threshold, 1e300);
  model.set_active(u.active, u.pinned);
  model.evaluate(packing, true);
  return u.rattlers;
}

BackboneStiffness backbone_stiffness(const NetworkModel& model, const Packing& p, int rattlers) {
  BackboneStiffness s;
  s.rattlers = rattlers;
  s.stiffness = model.stiffness();
  s.cell_dof = model.cell_dof();
  s.active = model.active();
  s.translation_dof.resize(p.size());
  s.rotation_dof.resize(p.size());
  for (int k = 0; k < p.size(); ++k) {
    s.translation_dof[k] = model.translation_dof(k);
    s.rotation_dof[k] = model.rotation_dof(k);
    if (s.active[k] && s.translation_dof[k] < 0) s.pinned = k;
  }
  s.frictional = model.frictional();
  s.symmetric = !model.frictional();
  s.cell_length = p.cell.length;
  s.diameter = p.mean_diameter();
  return s;
}

BackboneStiffness assemble_backbone_stiffness(const Packing& packing, double pressure, double skin,
                                              double backbone_threshold) {
  Packing p = packing;  // the model moves nothing, but evaluate reads fine positions
  NetworkModel model(p, pressure, skin);
  const int rattlers = prepare_backbone(model, p, backbone_threshold);
  return backbone_stiffness(model, p, rattlers);
}

}  // namespace granpack
