// Enthalpy minimisers (solvers/minimize): FIRE 2.0 and L-BFGS against Newton, mu = 0.
#include <doctest/doctest.h>

#include <cmath>

#include "approx.hpp"
#include "contact/static_forces.hpp"
#include "lattice.hpp"
#include "minimize/minimizer.hpp"
#include "model/errors.hpp"
#include "newton/newton_solver.hpp"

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
  NewtonOptions no;
  no.pressure = P;
  const NewtonSummary ns = NewtonSolver(no).run(pn);
  REQUIRE(ns.residual.max_force_residual < 1e-10);
  std::vector<MinimizerKind> kinds = {MinimizerKind::Fire};
  if (have_nlopt()) kinds.push_back(MinimizerKind::Lbfgs);
  for (MinimizerKind kind : kinds) {
    CAPTURE(static_cast<int>(kind));
    Packing p = start;
    MinimizeOptions o;
    o.pressure = P;
    o.tol_force = 1e-7;
    o.max_iterations = 200000;
    const MinimizeSummary s = minimize_enthalpy(p, o, kind);
    INFO(s.message);
    CHECK(s.equilibrium());
    CHECK(s.residual.max_force_residual < 1e-7);
    CHECK(s.residual.stress_error < 1e-7);
    CHECK(p.cell.volume() == test::rel(pn.cell.volume(), 1e-8));
    CHECK(p.contacts.size() == pn.contacts.size());
  }
}

TEST_CASE("minimize: friction is refused (no enthalpy to minimise)") {
  Packing p = jittered(2);
  p.material.friction = 0.3;
  MinimizeOptions o;
  o.pressure = 1e6;
  CHECK_THROWS_AS(minimize_enthalpy(p, o, MinimizerKind::Fire), InputError);
  o.pressure = -1.0;
  p.material.friction = 0.0;
  CHECK_THROWS_AS(minimize_enthalpy(p, o, MinimizerKind::Fire), InputError);
}
