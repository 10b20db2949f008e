// DEM with the stress-controlled cell: collisions and a lattice under pressure.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "analysis/equilibrium.hpp"
#include "contact/hertz_mindlin.hpp"
#include "dem/dem_solver.hpp"
#include "io/state_io.hpp"
#include "approx.hpp"
#include "lattice.hpp"

using namespace granpack;
using granpack::test::rel;

namespace {

// Two equal glass beads on the x axis, just touching, approaching at +-v.
Packing head_on_pair(double v, double damping) {
  Packing p;
  p.resize(2);
  p.material.damping = damping;
  p.material.friction = 0.0;
  const double a = 1e-3, L = 10 * a;
  p.cell.length = Vec3::Constant(L);
  p.radius = {a / 2, a / 2};
  p.position[0] = Vec3(L / 2 - a / 2, L / 2, L / 2);
  p.position[1] = Vec3(L / 2 + a / 2, L / 2, L / 2);
  p.velocity[0] = Vec3(v, 0, 0);
  p.velocity[1] = Vec3(-v, 0, 0);
  return p;
}

// Runs a fixed-cell DEM in chunks until the pair has separated; returns the final
// relative speed and checks that the energy never rises on the way.
double collide(Packing& p, double* max_energy_ratio, double time_step_fraction = 0.1) {
  DemOptions o;
  o.pressure = 1e4;  // only sets units and the stiffness floor here
  o.cell_control = CellControl::Fixed;
  o.max_steps = 20;
  o.time_step_fraction = time_step_fraction;
  DemSolver dem(o);
  const double e0 = kinetic_energy(p);
  *max_energy_ratio = 0.0;
  for (int chunk = 0; chunk < 5000; ++chunk) {
    dem.run(p);
    *max_energy_ratio = std::max(*max_energy_ratio, kinetic_energy(p) / e0);
    const double d = p.cell.minimum_image(p.position[1] - p.position[0]).norm();
    if (d > 1e-3 && p.velocity[1].x() > 0) break;
  }
  return (p.velocity[1] - p.velocity[0]).norm();
}

}  // namespace

TEST_CASE("dem: an undamped head-on collision conserves kinetic energy") {
  // Velocity Verlet is second order: the energy error of a collision falls as dt^2.
  double err[3];
  const double fractions[3] = {0.1, 0.05, 0.025};
  for (int k = 0; k < 3; ++k) {
    Packing p = head_on_pair(0.05, 0.0);
    double emax = 0.0;
    const double v_after = collide(p, &emax, fractions[k]);
    CHECK(p.velocity[1].x() > 0);  // rebounded
    err[k] = std::abs(v_after / 0.1 - 1.0);
  }
  MESSAGE("speed error at dt fractions 0.1, 0.05, 0.025: ", err[0], " ", err[1], " ", err[2]);
  CHECK(err[0] < 1e-3);
  CHECK(err[2] < 1e-4);
  CHECK(err[1] / err[2] > 2.5);  // ~4 for a second-order scheme
}

TEST_CASE("dem: damped collisions lose energy with a speed-independent restitution") {
  // With alpha = zeta sqrt(2 m K_N(h)) the damping scales like the Hertz stiffness, so the
  // restitution coefficient cannot depend on the impact speed.
  // In discrete time the contact's start and end are resolved to O(dt): the difference
  // between the two speeds is a discretisation error and must shrink with dt.
  const double speeds[2] = {0.01, 0.3};
  double spread[2];
  const double fractions[2] = {0.1, 0.02};
  for (int f = 0; f < 2; ++f) {
    double e_rest[2];
    for (int s = 0; s < 2; ++s) {
      Packing p = head_on_pair(speeds[s] / 2, 0.3);
      double emax = 0.0;
      e_rest[s] = collide(p, &emax, fractions[f]) / speeds[s];
      CHECK(emax <= 1.0 + 1e-9);  // energy must not rise
      CHECK(e_rest[s] > 0.0);
      CHECK(e_rest[s] < 1.0);
    }
    spread[f] = std::abs(e_rest[0] / e_rest[1] - 1.0);
  }
  MESSAGE("restitution spread over speeds at dt fractions 0.1, 0.02: ", spread[0], " ", spread[1]);
  CHECK(spread[0] < 1e-2);
  CHECK(spread[1] < 0.6 * spread[0]);
}

TEST_CASE("dem: an FCC lattice relaxes to its analytic density under pressure") {
  const double a = 1e-3, P = 1e5;
  Packing p = test::fcc_lattice(3, a, a);  // touching, no force
  p.material.friction = 0.3;
  // Equilibrium: sigma_aa = 2 sqrt(2) N / d^2 = P with N = E~ sqrt(a)/3 h^(3/2), d = a - h.
  const double Et = p.material.effective_modulus();
  double h = 0.0;
  for (int it = 0; it < 100; ++it) {
    const double d = a - h;
    h = std::pow(3.0 * P * d * d / (2.0 * std::sqrt(2.0) * Et * std::sqrt(a)), 2.0 / 3.0);
  }
  const double d = a - h;
  const double phi_expected = std::sqrt(2.0) * M_PI * a * a * a / (6.0 * d * d * d);
  DemOptions o;
  o.pressure = P;
  o.max_steps = 200000;
  DemSolver dem(o);
  const DemSummary s = dem.run(p);
  CHECK(s.equilibrium());
  CHECK(s.residual.stress_error < 1e-4);
  CHECK(p.solid_fraction() == rel(phi_expected, 1e-5));
  CHECK(p.contacts.size() == 6 * p.size());
  for (double hc : p.contacts.overlap) CHECK(hc == rel(h, 2e-4));
  MESSAGE("steps ", s.steps, " overlap ", p.contacts.overlap[0], " analytic ", h, " stress error ", s.residual.stress_error, " ke ", s.residual.kinetic_energy, " edot ", p.cell.strain_rate.transpose());
}

TEST_CASE("dem: the threaded force loop gives the serial result to round-off, and the same bits again") {
  // A jostled, compressed FCC block with friction: every pair kind (touching, sliding,
  // separating) in each thread's share of the pair list.
  const double a = 1e-3;
  Packing start = test::fcc_lattice(5, a, 0.999 * a);
  start.material.friction = 0.3;
  std::uint64_t state = 12345;
  auto uniform = [&state] {  // xorshift64*, in [-1, 1)
    state ^= state >> 12, state ^= state << 25, state ^= state >> 27;
    return static_cast<double>((state * 2685821657736338717ULL) >> 11) * 0x1.0p-52 - 1.0;
  };
  for (int k = 0; k < start.size(); ++k) {
    start.position[k] += 2e-3 * a * Vec3(uniform(), uniform(), uniform());
    start.velocity[k] = 0.05 * Vec3(uniform(), uniform(), uniform());
    start.angular_velocity[k] = 50.0 * Vec3(uniform(), uniform(), uniform());
  }
  // Under stress control, so that the stress sums (and the cell stiffness in its damping)
  // drive the cell and any error in them moves every grain.
  DemSummary summary[4];
  auto run = [&](int threads, DemSummary& s) {
    Packing p = start;
    DemOptions o;
    o.pressure = 1e5;
    o.max_steps = 300;
    o.threads = threads;
    s = DemSolver(o).run(p);
    return p;
  };
  const Packing serial = run(1, summary[0]), two = run(2, summary[1]),
                again = run(2, summary[2]), three = run(3, summary[3]);
  for (int r = 1; r < 4; ++r) {
    CHECK(summary[r].residual.stress_error == rel(summary[0].residual.stress_error, 1e-8));
    CHECK(summary[r].residual.max_force_residual ==
          rel(summary[0].residual.max_force_residual, 1e-6));
  }
  for (int q = 0; q < 3; ++q) CHECK(two.cell.length[q] == rel(serial.cell.length[q], 1e-14));
  REQUIRE(serial.contacts.size() > 2 * static_cast<std::size_t>(serial.size()));
  CHECK(two.contacts.size() == serial.contacts.size());
  CHECK(three.contacts.size() == serial.contacts.size());
  double dx = 0.0, dv = 0.0, vmax = 0.0;
  bool same_bits = true;
  for (int k = 0; k < serial.size(); ++k) {
    dx = std::max({dx, (two.position[k] - serial.position[k]).norm(),
                   (three.position[k] - serial.position[k]).norm()});
    dv = std::max({dv, (two.velocity[k] - serial.velocity[k]).norm(),
                   (three.velocity[k] - serial.velocity[k]).norm()});
    vmax = std::max(vmax, serial.velocity[k].norm());
    same_bits = same_bits && two.position[k] == again.position[k] &&
                two.velocity[k] == again.velocity[k] &&
                two.angular_velocity[k] == again.angular_velocity[k];
  }
  MESSAGE("threads vs serial after 300 steps: |dx| ", dx / a, " a, |dv| ", dv / vmax, " v_max");
#ifdef _OPENMP
  // The threaded path really ran: its per-thread sums associate differently, which over
  // 300 steps of a jostled packing leaves the serial bits somewhere.
  CHECK(dx + dv > 0.0);
#endif
  CHECK(dx < 1e-12 * a);
  CHECK(dv < 1e-9 * vmax);
  CHECK(same_bits);
}

TEST_CASE("dem: the least mean stress of a run tells a collapse from a rigid network's step") {
  // A D state (mu = 0.3, z* ~ 4.6) at 10 kPa. A rigid network's sqrt(10) step keeps the
  // mean static stress of order P: loading starts at P/sqrt(10) and rises; unloading
  // starts at sqrt(10) P and falls to P, overshooting little. The same network made
  // frictionless is hypostatic (z* < 6): it loses its rigidity at once and the stress
  // falls far below P (DemSummary::min_stress_ratio; cycle.csv's collapse column).
  const Packing start = read_state(std::string(GRANPACK_TEST_DATA) + "/D-n150-seed4-10kPa.gps");
  const double P0 = 1e4, f = std::sqrt(10.0);
  auto run = [&](double pressure, double friction, long max_steps) {
    Packing p = start;
    p.material.friction = friction;
    DemOptions o;
    o.pressure = pressure;
    o.inertia_max = 1e-3;
    o.max_steps = max_steps;
    return DemSolver(o).run(p);
  };
  const DemSummary up = run(P0 * f, 0.3, 200000);
  CHECK(up.equilibrium());
  CHECK(up.min_stress_ratio == rel(1.0 / f, 2e-4));  // the start: sigma = P0 to 1e-4
  const DemSummary down = run(P0 / f, 0.3, 200000);
  CHECK(down.equilibrium());
  CHECK(down.min_stress_ratio > 0.5);
  CHECK(down.min_stress_ratio < 1.0);  // the expansion overshoots a little
  const DemSummary frictionless = run(P0, 0.0, 5000);
  CHECK(frictionless.min_stress_ratio < 1e-2);
  MESSAGE("min stress / P: up ", up.min_stress_ratio, ", down ", down.min_stress_ratio, ", mu = 0 ",
          frictionless.min_stress_ratio);
}

TEST_CASE("dem: unloaded at I <= 1e-5, a D network collapses unless the cell may contract faster") {
  // The paper's D unloading bound, 1e-5, on a sqrt(10) decompression of a D state: with
  // the bound on both ways the network fails within 20 000 steps (its sliding contacts
  // let the stress fall below P and the cell, bounded, cannot contract to catch it: the
  // mean stress drops to ~1e-6 P, z from 4.1 to < 1); with the contraction bounded at
  // 1e-3 only, the step ends as the same step at I <= 1e-4 does (docs/validation.md).
  const Packing start = read_state(std::string(GRANPACK_TEST_DATA) + "/D-n150-seed4-10kPa.gps");
  const double P = 1e4 / std::sqrt(10.0);
  auto run = [&](double imax, double contraction, long max_steps, Packing& p) {
    p = start;
    DemOptions o;
    o.pressure = P;
    o.inertia_max = imax;
    o.inertia_max_contraction = contraction;
    o.max_steps = max_steps;
    return DemSolver(o).run(p);
  };
  Packing sym, asym, ref;
  const DemSummary s = run(1e-5, 0.0, 30000, sym);
  CHECK(s.min_stress_ratio < 1e-2);
  const DemSummary a = run(1e-5, 1e-3, 400000, asym);
  CHECK(a.equilibrium());
  CHECK(a.min_stress_ratio > 0.5);
  const DemSummary r = run(1e-4, 0.0, 400000, ref);
  CHECK(r.equilibrium());
  CHECK(std::fabs(asym.solid_fraction() - ref.solid_fraction()) < 2e-4);
  MESSAGE("min stress / P: both ways ", s.min_stress_ratio, ", contraction 1e-3 ",
          a.min_stress_ratio, " (", a.steps, " steps); Phi ", asym.solid_fraction(), " vs ",
          ref.solid_fraction(), " at 1e-4");
}
