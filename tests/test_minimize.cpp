// Enthalpy minimisers (solvers/minimize): FIRE 2.0 and L-BFGS against Newton, mu = 0.
#include <doctest/doctest.h>

#include <cmath>

#include "approx.hpp"
#include "contact/static_forces.hpp"
#include "lattice.hpp"
#include "minimize/minimizer.hpp"
#include "model/errors.hpp"
#include "newton/newton_solver.hpp"
#include "protocol/preparation.hpp"

using namespace granpack;

namespace {
Packing jittered(int cells) {
  Packing p = test::fcc_lattice(cells, 1e-3, 0.9995e-3);
  p.material.friction = 0.0;
  for (int k = 0; k < p.size(); ++k)
    p.position[k] += 2e-7 * Vec3(std::sin(7.0 * k), std::cos(3.0 * k), std::sin(5.0 * k + 1));
  return p;
}
double mean_stress(const Packing& p) {
  return stress_tensor(p, compute_static_forces(p)).trace() / 3.0;
}
}  // namespace

TEST_CASE("minimize: FIRE and L-BFGS reach the Newton equilibrium of a frictionless lattice") {
  Packing start = jittered(3);
  const double P = 1.5 * mean_stress(start);
  Packing pn = start;
  const NewtonSummary ns = NewtonSolver(NewtonOptions{}).run(pn, target_pressure(P));
  REQUIRE(ns.residual.max_force_residual < 1e-10);
  std::vector<MinimizerKind> kinds = {MinimizerKind::Fire};
  if (have_nlopt()) kinds.push_back(MinimizerKind::Lbfgs);
  for (MinimizerKind kind : kinds) {
    CAPTURE(static_cast<int>(kind));
    Packing p = start;
    MinimizeOptions o;
    const double tol = 1e-7;
    o.tol_force = tol;
    o.max_iterations = 200000;
    const MinimizeSummary s = minimize_enthalpy(p, o, kind, target_pressure(P));
    INFO(s.message);
    CHECK(s.equilibrium());
    CHECK(s.residual.max_force_residual < tol);
    CHECK(s.residual.stress_error < tol);
    CHECK(p.cell.volume() == test::rel(pn.cell.volume(), 1e-8));
    CHECK(p.contacts.size() == pn.contacts.size());
  }
}

TEST_CASE("minimize: friction is refused (no enthalpy to minimise)") {
  Packing p = jittered(2);
  p.material.friction = 0.3;
  MinimizeOptions o;
  CHECK_THROWS_AS(minimize_enthalpy(p, o, MinimizerKind::Fire, target_pressure(1e6)), InputError);
  p.material.friction = 0.0;
  CHECK_THROWS_WITH_AS(minimize_enthalpy(p, o, MinimizerKind::Fire, target_pressure(-1.0)),
                       doctest::Contains("pressure"), InputError);
}

TEST_CASE("minimize: L-BFGS takes a random packing through a sqrt(10) pressure step") {
  // A frictionless random packing at 10 kPa, the target 31.6 kPa: the cell must shrink
  // affinely and the grains rearrange. Unscaled, the cell coordinates (an affine mode ~n
  // times stiffer than a grain) made the first line search overshoot the cell (stress
  // error ~0.7, NLopt -1); scaled, L-BFGS brings both residuals down together.
  if (!have_nlopt()) return;
  PreparationOptions po;
  po.protocol = Protocol::A;
  po.gas.n = 150;
  po.gas.seed = 3;
  po.pressure = 1e4;
  Packing p = prepare(po).packing;
  MinimizeOptions o;
  const double P = 1e4 * std::sqrt(10.0);
  o.tol_force = 1e-4;
  const MinimizeSummary s = minimize_enthalpy(p, o, MinimizerKind::Lbfgs, target_pressure(P));
  INFO(s.message);
  CHECK(s.residual.stress_error < 1e-4);
  CHECK(s.residual.max_force_residual < 1e-3);
  CHECK(mean_stress(p) == test::rel(P, 1e-3));
}
