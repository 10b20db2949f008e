#include "moduli/fixed_strain.hpp"

#include <algorithm>

#include "model/errors.hpp"
#include "moduli/elastic_moduli.hpp"
#include "moduli/strain_columns.hpp"
#include "quasistatic/network_model.hpp"
#include "quasistatic/sparse_solver.hpp"

namespace granpack {

void FixedStrainOptions::validate() const { check_fields(*this, "FixedStrainOptions"); }

FixedStrainSummary relax_fixed_strain(Packing& p, const FixedStrainOptions& o) {
  o.validate();
  if (!(p.pressure > 0.0))
    throw InputError("relax --strain: the state has no pressure P > 0 (the unit P a^2 of the residual)");
  NetworkModel model(p, p.pressure, o.skin);
  model.begin_increment(p);
  if (o.stick) model.set_statuses(SlipStatus::Stick);
  model.set_return_mapping(model.frictional() && !o.stick);
  if (set_backbone_unknowns(model, p, 1e-4) < 0)
    throw InputError("relax --strain: the state has no backbone (a loose cluster): nothing to relax");
  model.apply_affine(p, o.strain);
  const int nu = model.dofs() - 3;
  const double unit = p.pressure * p.mean_diameter() * p.mean_diameter();
  FixedStrainSummary s;
  auto residual = [&]() { return nu ? model.residual().head(nu).cwiseAbs().maxCoeff() / unit : 0.0; };
  SparseSolver solver(LinearSolverKind::Auto);
  NetworkModel::Snapshot snap;
  model.evaluate(p, true);
  double k_normal = 0.0;  // <K_N>, N/m
  {
    const auto blocks = model.contact_blocks(p);
    for (const auto& b : blocks) k_normal += b.state.k_normal / blocks.size();
  }
  for (; s.iterations < o.max_iterations; ++s.iterations) {
    s.residual = residual();
    if (s.residual < std::max(o.tol_force, 10.0 * model.round_off_floor())) {
      s.converged = true;
      break;
    }
    Eigen::SparseMatrix<double> K = model.stiffness().topLeftCorner(nu, nu);
    stiffen_trivial_mechanisms(model, p, k_normal, K);  // a modified Newton: same equilibrium
    Eigen::VectorXd x;
    if (!solver.factorize(K, !model.frictional()) || !solver.solve(model.residual().head(nu), x)) break;
    Eigen::VectorXd dq = Eigen::VectorXd::Zero(model.dofs());
    dq.head(nu) = x;  // K~ dq~ = f~ (K~ = -df~/dq~); the cell strains stay
    // Backtracking on the largest force component: halve a step that does not reduce it.
    model.save(p, snap);
    bool reduced = false;
    double t = 1.0;
    for (int half = 0; half < 20 && !reduced; ++half, t *= 0.5) {
      model.apply_step(p, dq, t);
      model.evaluate(p, true);
      reduced = residual() < s.residual;
      if (!reduced) model.restore(p, snap);
    }
    if (!reduced) {  // stalled (the round-off floor, or no descent): the last state
      model.evaluate(p, true);
      break;
    }
  }
  model.evaluate(p, false);
  s.residual = residual();
  s.stress = stress_volume(model, p) / p.cell.volume();
  model.commit(p);
  return s;
}

}  // namespace granpack
