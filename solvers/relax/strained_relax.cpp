#include "relax/strained_relax.hpp"

#include <chrono>

#include "contact/static_forces.hpp"
#include "dem/dem_solver.hpp"
#include "minimize/minimizer.hpp"
#include "model/errors.hpp"
#include "model/fine_position.hpp"
#include "relax/relax_stages.hpp"

namespace granpack {

namespace {

Eigen::Matrix<double, 6, 1> voigt(const Mat3& s) {
  Eigen::Matrix<double, 6, 1> v;
  v << s(0, 0), s(1, 1), s(2, 2), s(1, 2), s(0, 2), s(0, 1);
  return v;
}

// The criteria without the stress one (the cell is held; no velocities for a quasistatic
// result, the DEM's kinetic energy otherwise).
void judge_at_fixed_cell(RelaxSummary& r, const EquilibriumCriteria& c) {
  const EquilibriumReport& e = r.residual;
  r.residual.equilibrium = e.max_force_residual < c.tol_force &&
                           e.max_moment_residual < c.tol_force && e.kinetic_energy < c.tol_energy;
  if (r.termination == Termination::Converged && !r.residual.equilibrium)
    r.termination = Termination::NoConvergence;
}

// x -> (1 + e) o x, L -> (1 + e) o L (double-double positions kept).
void strain_affinely(Packing& p, const Vec3& e) {
  if (!p.has_fine_positions()) p.position_fine.assign(p.size(), Vec3::Zero());
  for (int k = 0; k < p.size(); ++k) fine::scale(p.position[k], p.position_fine[k], e);
  fine::scale(p.cell.length, p.cell.length_fine, e);
}

void run_newton(Packing& p, const RelaxOptions& o, const FixedStrainOptions& f,
                StrainedRelaxResult& out) {
  FixedStrainOptions g = f;
  g.tol_force = o.newton.tol_force;
  p.pressure = o.target.pressure;
  const FixedStrainSummary s = relax_fixed_strain(p, g);
  RelaxSummary& r = out.summary;
  r.iterations += s.iterations;
  r.factorizations += s.iterations;
  r.termination = s.converged ? Termination::Converged : Termination::NoConvergence;
  r.message = "newton at the fixed cell: force residual " + sci(s.residual) + " P a^2 after " +
              std::to_string(s.iterations) + " iterations";
  out.stress = s.stress;
}

void run_dem_stage(Packing& p, const RelaxOptions& o, const Vec3& strain,
                   const EquilibriumCriteria& criteria, RelaxSummary& r) {
  DemOptions d = dem_options(o);
  d.cell_control = CellControl::Strain;
  d.strain_target = strain;
  d.criteria = criteria;
  const DemSummary s = DemSolver(d).run(p);
  add(r, s);
  r.message = "dem at the fixed cell: " + s.message;
}

void run_minimizer(Packing& p, const RelaxOptions& o, const Vec3& strain, RelaxSummary& r) {
  if (p.material.friction > 0.0)
    throw InputError("relax --strain --solver " + to_string(o.solver) +
                     ": needs mu = 0 (the minimisers need the elastic energy; use newton, dem "
                     "or auto with friction)");
  strain_affinely(p, strain);
  MinimizeOptions m = o.minimize;
  m.fixed_cell = true;
  const MinimizeSummary s = minimize_enthalpy(
      p, m, o.solver == SolverKind::Lbfgs ? MinimizerKind::Lbfgs : MinimizerKind::Fire, o.target);
  r.iterations += s.iterations;
  r.minimizer_steps += s.iterations;
  r.residual = s.residual;
  r.termination = s.termination;
  r.message = to_string(o.solver) + " at the fixed cell: " + s.message;
}

}  // namespace

StrainedRelaxResult relax_strained(Packing& p, const RelaxOptions& o, const FixedStrainOptions& f) {
  o.validate();
  f.validate();
  if (f.stick && o.solver != SolverKind::Newton)
    throw InputError("relax --strain-stick: needs --solver newton (got " + to_string(o.solver) +
                     "): only Newton's fixed statuses hold every contact on the stick branch; "
                     "the other back-ends follow the friction law");
  const auto t0 = std::chrono::steady_clock::now();
  StrainedRelaxResult out;
  RelaxSummary& r = out.summary;
  r.solver = o.solver;
  switch (o.solver) {
    case SolverKind::Newton:
      run_newton(p, o, f, out);
      break;
    case SolverKind::Dem:
      run_dem_stage(p, o, f.strain, o.target.criteria, r);
      break;
    case SolverKind::Auto: {
      EquilibriumCriteria loose = o.target.criteria;
      loose.tol_force = o.automatic.switch_tol_force;
      loose.tol_energy = o.automatic.switch_tol_energy;
      run_dem_stage(p, o, f.strain, loose, r);
      const std::string dem = r.message;
      FixedStrainOptions at_cell = f;
      at_cell.strain.setZero();  // DEM left the cell at the strained lengths
      run_newton(p, o, at_cell, out);
      r.message = dem + "; then " + r.message;
      break;
    }
    case SolverKind::Lbfgs:
    case SolverKind::Fire:
      run_minimizer(p, o, f.strain, r);
      break;
  }
  const ContactForces cf = compute_static_forces(p);
  if (o.solver != SolverKind::Newton && o.solver != SolverKind::Auto)
    out.stress = voigt(stress_tensor(p, cf));
  std::vector<Vec3> force, moment;
  accumulate_grain_loads(p, cf, force, moment);
  const EquilibriumReport e = check_equilibrium(p, force, moment, stress_tensor(p, cf),
                                                o.target.pressure, o.target.criteria);
  const double kinetic = r.residual.kinetic_energy;
  r.residual = e;
  r.residual.kinetic_energy = o.solver == SolverKind::Dem ? kinetic : 0.0;
  judge_at_fixed_cell(r, o.target.criteria);
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace granpack
