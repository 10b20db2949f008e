// The minimum-elastic-energy force network of a frozen contact network
// (solvers/network/min_energy_forces.hpp): lattices whose network is known by symmetry, the
// optimality conditions checked apart from Ipopt on a disordered packing, and a frictional
// packing whose own forces must cost more.
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "approx.hpp"
#include "contact/hertz_mindlin.hpp"
#include "contact/static_forces.hpp"
#include "io/state_io.hpp"
#include "lattice.hpp"
#include "model/errors.hpp"
#include "network/force_bounds.hpp"
#include "network/min_energy_forces.hpp"
#include "network/rigidity.hpp"
#include "newton/newton_solver.hpp"

using namespace granpack;
using test::rel;

namespace {

constexpr double kDiameter = 1e-3;

Packing d_packing() {
  return read_state(std::string(GRANPACK_TEST_DATA) + "/D-n150-seed4-10kPa.gps");
}

// Least-squares residual of v over the range of [G^T | D] (rows: the contacts kept), relative
// to |v|: 0 when v is the normal deflection field of a displacement of the backbone grains
// and a diagonal strain of the cell, D_c,a = n_c,a r_c,a.
double incompatibility(const Eigen::MatrixXd& GtD, const Eigen::VectorXd& v) {
  const Eigen::VectorXd y = GtD.colPivHouseholderQr().solve(v);
  return (GtD * y - v).norm() / v.norm();
}

}  // namespace

TEST_CASE("minimum-energy forces: an FCC lattice under pressure carries its uniform force") {
  // Frictionless and frictional: the FCC lattice at spacing d < a has h = 3n + 3 (resp.
  // 12n + 3) self-stresses, so equilibrium alone does not fix its forces (the simple cubic
  // bounds of test_force_bounds.cpp show how far they can range); the least energy is the
  // symmetric network, every N = P d^2 / sqrt(2) (its own force) and T = 0.
  for (double mu : {0.0, 0.3}) {
    CAPTURE(mu);
    Packing p = test::fcc_lattice(3, kDiameter, 0.999 * kDiameter);
    p.material.friction = mu;
    const ContactForces f = compute_static_forces(p);
    const MinEnergyForces me = min_energy_forces(p, f);
    CHECK(me.solved);
    REQUIRE(me.contact.size() == 6 * static_cast<std::size_t>(p.size()));
    const double n0 = f.normal_force[0];
    for (std::size_t q = 0; q < me.contact.size(); ++q) {
      CHECK(me.normal[q] == rel(n0, 1e-7));
      CHECK(me.tangential[q].norm() < 1e-7 * n0);
    }
    CHECK(me.energy == rel(me.actual_energy, 1e-9));
    CHECK(me.mean_abs_difference < 1e-7);
    CHECK(me.sliding == 0);
    // W* = N_c (3/5) k^{-2/3} N^{5/3} = N_c (3/5) N h (h = (N/k)^{2/3}).
    CHECK(me.energy == rel(6.0 * p.size() * 0.6 * n0 * f.overlap[0], 1e-7));
  }
}

TEST_CASE(
    "minimum-energy forces: frictionless, the deflections are compatible, the state's are not") {
  // With mu = 0 the least complementary energy's stationarity is h(N*) = G^T u + sum_a e_a D_a
  // on every contact that carries force (Lagrange multipliers u of the grain balances, e of
  // the pressure rows): the deflections h = (N*/k)^{2/3} come from a motion of the grains and
  // a strain of the cell. Checked here by least squares, apart from Ipopt, on an FCC lattice
  // of unequal grains (radii 0.5 a (1 +- 3e-4), spacing 0.999 a) in its Newton equilibrium:
  // its forces differ from contact to contact, and so do k_c. The state's own overlaps are
  // not compatible: the network is hyperstatic (3n + 3 self-stresses) and the unequal radii
  // are a misfit no motion of the grains closes, which sets the self-stress between the two
  // networks (docs/analysis.md).
  Packing p = test::fcc_lattice(3, kDiameter, 0.999 * kDiameter);
  p.material.friction = 0.0;
  for (int k = 0; k < p.size(); ++k) p.radius[k] *= 1.0 + 3e-4 * std::sin(7.0 * k + 1.0);
  {
    const double P = stress_tensor(p, compute_static_forces(p)).trace() / 3.0;
    REQUIRE(NewtonSolver(NewtonOptions{}).run(p, target_pressure(P)).residual.max_force_residual <
            1e-10);
  }
  const ContactForces f = compute_static_forces(p);
  double lo = 1e300, hi = 0.0;
  for (double n : f.normal_force) lo = std::min(lo, n), hi = std::max(hi, n);
  REQUIRE(hi > 1.5 * lo);
  const MinEnergyForces me = min_energy_forces(p, f);
  CHECK(me.solved);
  CHECK(me.equality_residual < 1e-8);
  RigidityOptions ro;
  const EquilibriumMatrix em = equilibrium_matrix(p, f, ro, false);
  REQUIRE(em.contacts == static_cast<int>(me.contact.size()));
  // Rows: the contacts carrying force in the network; columns: G^T, then D.
  std::vector<int> kept;
  for (std::size_t q = 0; q < me.contact.size(); ++q)
    if (me.normal[q] > 1e-3 * me.mean_force) kept.push_back(static_cast<int>(q));
  REQUIRE(kept.size() > 3 * me.contact.size() / 4);
  const Eigen::MatrixXd Gt = Eigen::MatrixXd(em.G).transpose();
  Eigen::MatrixXd GtD(kept.size(), Gt.cols() + 3);
  Eigen::VectorXd h_star(kept.size()), h_state(kept.size());
  for (std::size_t r = 0; r < kept.size(); ++r) {
    const int q = kept[r];
    const int c = me.contact[q];
    REQUIRE(em.column[c] == q);
    GtD.row(r).head(Gt.cols()) = Gt.row(q);
    for (int a = 0; a < 3; ++a) GtD(r, Gt.cols() + a) = f.normal[c][a] * f.branch[c][a];
    const PairParams pp = PairParams::make(p.material, p.radius[f.i[c]], p.radius[f.j[c]],
                                           p.mass(f.i[c]), p.mass(f.j[c]));
    const double k = (2.0 / 3.0) * pp.modulus * std::sqrt(pp.eff_radius);
    h_star[r] = std::cbrt((me.normal[q] / k) * (me.normal[q] / k));
    h_state[r] = f.overlap[c];
  }
  const double star = incompatibility(GtD, h_star);
  const double state = incompatibility(GtD, h_state);
  CAPTURE(star);
  CAPTURE(state);
  CHECK(star < 1e-6);
  CHECK(state > 1e3 * star);
  // The network the state's forces are not: a self-stress apart, and more energy.
  CHECK(me.mean_abs_difference > 1e-2);
  CHECK(me.actual_energy > me.energy);
}

TEST_CASE("minimum-energy forces: a frictional packing's own forces cost more and are admissible") {
  const Packing p = d_packing();
  const ContactForces f = compute_static_forces(p);
  const MinEnergyForces me = min_energy_forces(p, f);
  CHECK(me.solved);
  CHECK(me.equality_residual < 1e-8);
  CHECK(me.actual_energy > me.energy);
  const double mu = p.material.friction;
  double sum_n = 0.0;
  for (std::size_t q = 0; q < me.contact.size(); ++q) {
    CHECK(me.normal[q] >= 0.0);
    CHECK(me.tangential[q].norm() <= mu * me.normal[q] + 1e-6 * me.mean_force);
    CHECK(std::abs(me.tangential[q].dot(f.normal[me.contact[q]])) < 1e-12 * me.mean_force);
    sum_n += me.normal[q];
  }
  CHECK(me.sliding > 0);
  CHECK(me.actual_sliding > 0);
  // Within the bounds of the admissible set (contact 128, test_force_bounds.cpp's bracket:
  // [0.2350, 0.2364] to [3.5117, 3.5132] <N>).
  for (std::size_t q = 0; q < me.contact.size(); ++q)
    if (me.contact[q] == 128) {
      CHECK(me.normal[q] / me.mean_force >= 0.2350);
      CHECK(me.normal[q] / me.mean_force <= 3.5132);
    }
  // The mean normal force is not fixed by the admissible set (only sum N |r| is), but |r|
  // differs from a by the overlaps alone.
  CHECK(sum_n / me.contact.size() == rel(me.mean_force, 1e-3));
}

TEST_CASE("minimum-energy forces: with friction, the deflections are compatible off the cones") {
  // The stationarity of W* with friction: on every contact that carries force,
  //   (h(N*), T*_1 / K_T, T*_2 / K_T) = (G^T u + sum_a e_a D_a)_c + s_c grad g_c,
  // the normal deflection and the tangential spring's stretch come from a motion of the grains
  // (rotations included) and a strain of the cell, plus, on a contact at the Coulomb limit, a
  // multiple s_c of its cone's normal (mu^2 N, -T_1, -T_2). Checked by least squares apart
  // from Ipopt on the D packing; the same check with the tangential springs taken twice as
  // stiff or half as stiff must fail (review of 2026-12-20: 1.5e-10 against 2-5e-2).
  const Packing p = d_packing();
  const ContactForces f = compute_static_forces(p);
  const MinEnergyForces me = min_energy_forces(p, f);
  REQUIRE(me.solved);
  RigidityOptions ro;
  const EquilibriumMatrix em = equilibrium_matrix(p, f, ro, false);
  const double mu = p.material.friction;
  const Eigen::MatrixXd Gt = Eigen::MatrixXd(em.G).transpose();
  std::vector<int> kept, sliding;
  for (std::size_t q = 0; q < me.contact.size(); ++q) {
    if (me.normal[q] < 1e-3 * me.mean_force) continue;  // the apex: N >= 0 active
    kept.push_back(static_cast<int>(q));
    if (me.tangential[q].norm() > (1.0 - 1e-4) * mu * me.normal[q])
      sliding.push_back(static_cast<int>(q));
  }
  REQUIRE(!sliding.empty());
  const long rows = 3 * static_cast<long>(kept.size());
  const long cols = Gt.cols() + 3 + static_cast<long>(sliding.size());
  // The residual of the fit with the tangential springs scaled by `stiffer`.
  auto misfit = [&](double stiffer) {
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(rows, cols);
    Eigen::VectorXd v(rows);
    int next_slide = 0;
    for (std::size_t r = 0; r < kept.size(); ++r) {
      const int q = kept[r];
      const int c = me.contact[q];
      const int col = em.column[c];
      Vec3 t1, t2;
      tangent_basis(f.normal[c], t1, t2);
      const Vec3 e[3] = {f.normal[c], t1, t2};
      const double T[3] = {0.0, me.tangential[q].dot(t1), me.tangential[q].dot(t2)};
      const PairParams pp = PairParams::make(p.material, p.radius[f.i[c]], p.radius[f.j[c]],
                                             p.mass(f.i[c]), p.mass(f.j[c]));
      const double k = (2.0 / 3.0) * pp.modulus * std::sqrt(pp.eff_radius);
      const double kt = stiffer * pp.tangential_ratio *
                        hertz_normal_stiffness(pp.modulus, pp.eff_radius, f.overlap[c]);
      for (int a = 0; a < 3; ++a) {
        const long row = 3 * static_cast<long>(r) + a;
        M.row(row).head(Gt.cols()) = Gt.row(col + a);
        for (int d = 0; d < 3; ++d) M(row, Gt.cols() + d) = e[a][d] * f.branch[c][d];
        v[row] = a == 0 ? std::cbrt((me.normal[q] / k) * (me.normal[q] / k)) : T[a] / kt;
      }
      if (next_slide < static_cast<int>(sliding.size()) && sliding[next_slide] == q) {
        const long sc = Gt.cols() + 3 + next_slide++;
        M(3 * static_cast<long>(r), sc) = mu * mu * me.normal[q];
        M(3 * static_cast<long>(r) + 1, sc) = -T[1];
        M(3 * static_cast<long>(r) + 2, sc) = -T[2];
      }
    }
    return incompatibility(M, v);
  };
  const double right = misfit(1.0), stiff = misfit(2.0), soft = misfit(0.5);
  CAPTURE(right);
  CAPTURE(stiff);
  CAPTURE(soft);
  CHECK(right < 1e-6);
  CHECK(stiff > 1e3 * right);
  CHECK(soft > 1e3 * right);
}

TEST_CASE("minimum-energy forces: bad options are refused") {
  const Packing p = d_packing();
  const ContactForces f = compute_static_forces(p);
  MinEnergyForcesOptions o;
  o.tolerance = 0.0;
  CHECK_THROWS_AS(min_energy_forces(p, f, o), InputError);
  o = MinEnergyForcesOptions{};
  o.sliding_tolerance = 1.0;
  CHECK_THROWS_AS(min_energy_forces(p, f, o), InputError);
}
