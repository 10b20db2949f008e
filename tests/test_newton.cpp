// The Newton solver (solvers/newton) on small packings: convergence to 1e-10, agreement
// with DEM, and the hard cases of the design card (STYLE.md 9; DESIGN.md "Solvers").
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>

#include "analysis/backbone.hpp"
#include "analysis/state_report.hpp"
#include "approx.hpp"
#include "contact/static_forces.hpp"
#include "dem/dem_solver.hpp"
#include "io/native_state.hpp"
#include "io/state_io.hpp"
#include "lattice.hpp"
#include "model/errors.hpp"
#include "newton/forcing_term.hpp"
#include "newton/newton_solver.hpp"
#include "protocol/preparation.hpp"
#include "protocol/pressure_cycle.hpp"
#include "relax/relaxer.hpp"

using namespace granpack;

namespace {

// Prepared states are shared by the cases (each preparation costs seconds).
const Packing& prepared(Protocol protocol, int n, double pressure, unsigned seed = 1) {
  static std::map<std::tuple<int, int, double, unsigned>, Packing> cache;
  const auto key = std::make_tuple(static_cast<int>(protocol), n, pressure, seed);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  PreparationOptions o;
  o.protocol = protocol;
  o.gas.n = n;
  o.gas.seed = seed;
  o.pressure = pressure;
  return cache.emplace(key, prepare(o).packing).first->second;
}

// States of tests/data, prepared once by `prepare` (D, mu = 0.3, 10 kPa) and kept as files:
// the Newton cases below need a state with a given property (x0 > 10 %, a residual that
// climbs), which a preparation by DEM has or loses with the DEM's round-off (2026-12-18:
// a faster rotation of T changed four of them). Written with
//   granpack prepare --protocol D --n N --seed S --pressure 1e4 -o tests/data/D-nN-seedS-10kPa.gps
const Packing& fixture(const std::string& name) {
  static std::map<std::string, Packing> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  return cache.emplace(name, read_state(std::string(GRANPACK_TEST_DATA) + "/" + name)).first->second;
}

NewtonSummary newton(Packing& p, double pressure, double tol = 1e-10) {
  NewtonOptions o;
  o.tol_force = tol;
  NewtonSolver s(o);
  return s.run(p, target_pressure(pressure));
}

bool tight(const NewtonSummary& s, double tol = 1e-10) {
  return (s.equilibrium() || s.round_off_limited) && s.residual.max_force_residual < tol &&
         s.residual.stress_error < tol && s.residual.max_moment_residual < tol;
}

std::set<std::pair<int, int>> backbone_contacts(const Packing& p) {
  const ContactForces f = compute_static_forces(p);
  const Backbone b = find_backbone(p, f);
  std::set<std::pair<int, int>> s;
  for (std::size_t c = 0; c < f.size(); ++c)
    if (b.contact_active[c]) s.insert({f.i[c], f.j[c]});
  return s;
}

// Contacts of `b` that `a` does not have.
std::size_t missing_from(const std::set<std::pair<int, int>>& a, const std::set<std::pair<int, int>>& b) {
  std::size_t k = 0;
  for (const auto& c : b) k += !a.count(c);
  return k;
}

// Static residuals of a state as `analyze` computes them.
EquilibriumReport static_residual(const Packing& p, double pressure) {
  const ContactForces f = compute_static_forces(p);
  std::vector<Vec3> force, moment;
  accumulate_grain_loads(p, f, force, moment);
  return check_equilibrium(p, force, moment, stress_tensor(p, f), pressure, {});
}

}  // namespace

RelaxSummary relax_auto(Packing& p, double pressure) {
  RelaxOptions o;
  o.solver = SolverKind::Auto;
  o.target.pressure = pressure;
  return relax(p, o);
}

double mean_stress(const Packing& p) {
  return stress_tensor(p, compute_static_forces(p)).trace() / 3.0;
}

TEST_CASE("newton: a jittered FCC lattice converges quadratically to 1e-11 (mu = 0 and 0.3)") {
  for (double mu : {0.0, 0.3}) {
    CAPTURE(mu);
    Packing p = test::fcc_lattice(3, 1e-3, 0.9995e-3);
    p.material.friction = mu;
    for (int k = 0; k < p.size(); ++k)
      p.position[k] += 1e-7 * Vec3(std::sin(7.0 * k), std::cos(3.0 * k), std::sin(5.0 * k + 1));
    const double P = 1.2 * mean_stress(p);
    const NewtonSummary s = newton(p, P, 1e-11);
    INFO(s.message);
    CHECK(tight(s, 1e-11));
    CHECK(s.iterations <= 12);
    CHECK(s.rattlers == 0);
    const EquilibriumReport r = static_residual(p, P);  // what analyze sees
    CHECK(r.max_force_residual < 1e-10);
    CHECK(r.max_moment_residual < 1e-10);
    CHECK(r.stress_error < 1e-10);
  }
}

TEST_CASE("newton: a perfect lattice (degenerate symmetric contacts) follows pressure steps") {
  // Every contact equivalent, forces balanced by symmetry: the stiffness has the exact
  // degeneracies of the lattice. mu = 0.3; P x 3, then / sqrt(10).
  Packing p = test::fcc_lattice(2, 1e-3, 0.9995e-3);
  p.material.friction = 0.3;
  const double P0 = mean_stress(p);
  for (double P : {P0, 3.0 * P0, 3.0 * P0 / std::sqrt(10.0)}) {
    CAPTURE(P);
    const NewtonSummary s = newton(p, P);
    INFO(s.message);
    CHECK(tight(s));
    CHECK(static_cast<int>(p.contacts.size()) == 6 * p.size());
  }
}

TEST_CASE("newton: Newton and DEM reach the same state on a small frictionless packing") {
  const Packing& start = prepared(Protocol::A, 150, 1e4);
  Packing pn = start, pd = start;
  pn.material.friction = pd.material.friction = 0.0;
  const NewtonSummary s = newton(pn, 1e4);
  INFO(s.message);
  CHECK(tight(s));
  DemOptions o;
  o.pressure = 1e4;
  o.criteria.tol_force = 1e-5;  // DEM's tight equilibria are slow: that is Newton's point
  o.criteria.tol_energy = 1e-10;
  o.max_steps = 400000;
  DemSolver dem(o);
  const DemSummary ds = dem.run(pd);
  REQUIRE(ds.equilibrium());
  CHECK(pn.solid_fraction() == test::rel(pd.solid_fraction(), 1e-5));
  const auto cn = backbone_contacts(pn), cd = backbone_contacts(pd);
  std::size_t common = 0;
  for (const auto& c : cn) common += cd.count(c);
  CHECK(common >= cn.size() - 2);  // the same network, up to contacts at the threshold
  CHECK(cd.size() <= cn.size() + 2);
}

TEST_CASE("newton: a rattler-rich mu = 0.3 packing (x0 > 10 %) and its history for DEM") {
  // x0 = 10.5 % (D at n = 200 has 4.5-13 % over seeds 1-16).
  Packing p = fixture("D-n200-seed9-10kPa.gps");
  const StateReport before = analyze_state(p, 1e4);
  CHECK(before.x0 > 0.10);
  const NewtonSummary s = newton(p, 1e4);
  INFO(s.message);
  CHECK(tight(s));
  CHECK(s.rattlers >= before.rattlers);
  // The written history gives analyze the same residuals...
  const EquilibriumReport r = static_residual(p, 1e4);
  CHECK(r.max_force_residual < 1e-9);
  CHECK(r.max_moment_residual < 1e-9);
  CHECK(r.stress_error < 1e-9);
  // ...and a DEM run starting there finds it in equilibrium at once.
  DemOptions o;
  o.pressure = 1e4;
  o.criteria.tol_force = 1e-8;
  DemSolver dem(o);
  const DemSummary ds = dem.run(p);
  CHECK(ds.equilibrium());
  CHECK(ds.steps <= 20);
  const StateReport after = analyze_state(p, 1e4);
  CHECK(after.x0 == test::rel(before.x0, 0.2));
  CHECK(after.phi == test::rel(before.phi, 1e-3));
}

TEST_CASE("newton: inexact linear solves (forcing terms, reused factors) give the exact-solve state") {
  // mu = 0.3, a 20 % compression: GMRES to eta ~ (|f_k|/|f_k-1|)^2 <= 1e-3
  // with the last factor reused, against every system solved to 1e-10 with a fresh one.
  Packing exact = fixture("D-n200-seed9-10kPa.gps");
  Packing inexact = exact;
  NewtonOptions o;
  const SolveTarget at = target_pressure(1.2e4);
  o.inexact = false;
  o.reuse_factors = false;
  const NewtonSummary se = NewtonSolver(o).run(exact, at);
  o.inexact = true;
  o.reuse_factors = true;
  const NewtonSummary si = NewtonSolver(o).run(inexact, at);
  INFO(se.message);
  INFO(si.message);
  CHECK(tight(se));
  CHECK(tight(si));
  CHECK(si.krylov_iterations < se.krylov_iterations);
  CHECK(si.factorizations < se.factorizations);
  CHECK(missing_from(backbone_contacts(exact), backbone_contacts(inexact)) == 0);
  CHECK(missing_from(backbone_contacts(inexact), backbone_contacts(exact)) == 0);
  CHECK(inexact.solid_fraction() == test::rel(exact.solid_fraction(), 1e-9));
}

TEST_CASE("newton: the forcing term is Eisenstat-Walker's, without oversolving the last step") {
  const double eta_max = 1e-3, terminal = 1e-11;
  // An increment's first iteration (no previous residual): the loosest term.
  CHECK(forcing_term(1e-2, -1.0, terminal, eta_max) == eta_max);
  // Far from the target: choice 2, 0.9 (|f| / |f_prev|)^2.
  CHECK(forcing_term(1e-2, 1.0, terminal, eta_max) == test::rel(0.9e-4, 1e-12));
  // Linear convergence: capped at eta_max.
  CHECK(forcing_term(0.5, 1.0, terminal, eta_max) == eta_max);
  // Close to the target: choice 2 asks 0.9 (1e-3)^2 = 9e-7, but a linear residual of
  // `terminal` already meets the stopping test: eta |f| = terminal.
  CHECK(forcing_term(1e-7, 1e-4, terminal, eta_max) == test::rel(1e-4, 1e-12));
  // The last step of D at 10 -> 31.6 MPa (n = 4000): |f| 1.4e-9 after 1.8e-5 asked
  // 5e-9; eta_max now.
  CHECK(forcing_term(1.4e-9, 1.8e-5, terminal, eta_max) == eta_max);
  // Along a run: never tighter than choice 2, never looser than eta_max, and never a
  // linear residual eta |f| tighter than `terminal` (unless eta_max |f| is).
  for (double f = 1e-1, prev = 1.0; f > 1e-14; prev = f, f *= 1e-2) {
    const double eta = forcing_term(f, prev, terminal, eta_max);
    CHECK(eta >= std::min(eta_max, 0.9 * (f / prev) * (f / prev)));
    CHECK(eta <= eta_max);
    CHECK(eta * f >= std::min(terminal, eta_max * f) * (1.0 - 1e-12));
  }
}

TEST_CASE("newton: the slip-free and completed preconditioners give the state of the symmetric-part one") {
  // mu = 0.3, a 20 % compression (some contacts slide): GMRES preconditioned by the factor
  // of sym(K~), of sym(K~ without mu K_N t^ n^T) and of sym(K~) completed per sliding
  // contact must converge to the same equilibrium (GMRES tests the residual of the true K~).
  // The whole path with each matrix, not their values (tests/test_stiffness.cpp has those):
  // a preconditioner that is merely poor costs iterations here, not the state.
  Packing sym = fixture("D-n200-seed9-10kPa.gps");
  NewtonOptions o;
  const SolveTarget at = target_pressure(1.2e4);
  o.preconditioner = PreconditionerMatrix::Stiffness;
  const NewtonSummary ss = NewtonSolver(o).run(sym, at);
  INFO(ss.message);
  CHECK(tight(ss));
  for (PreconditionerMatrix kind : {PreconditionerMatrix::SlipFree, PreconditionerMatrix::Completed}) {
    Packing other = fixture("D-n200-seed9-10kPa.gps");
    o.preconditioner = kind;
    const NewtonSummary so = NewtonSolver(o).run(other, at);
    INFO(so.message);
    CHECK(tight(so));
    CHECK(so.sliding > 0);
    CHECK(missing_from(backbone_contacts(sym), backbone_contacts(other)) == 0);
    CHECK(missing_from(backbone_contacts(other), backbone_contacts(sym)) == 0);
    CHECK(other.solid_fraction() == test::rel(sym.solid_fraction(), 1e-9));
  }
}

TEST_CASE("newton: the step bound on rotations changes the path, not the equilibrium") {
  // mu = 0.3, a 20 % compression. Bounded as translations are (|a theta| <= the mean
  // overlap), the steps along the nearly free rotations of grains whose contacts slide
  // are cut; at 100x (the default) they are not. Both must reach the same state.
  Packing tight_bound = fixture("D-n200-seed9-10kPa.gps");
  Packing loose_bound = tight_bound;
  NewtonOptions o;
  const SolveTarget at = target_pressure(1.2e4);
  o.rotation_step_bound = 1.0;
  const NewtonSummary st = NewtonSolver(o).run(tight_bound, at);
  o.rotation_step_bound = 100.0;
  const NewtonSummary sl = NewtonSolver(o).run(loose_bound, at);
  INFO(st.message);
  INFO(sl.message);
  CHECK(tight(st));
  CHECK(tight(sl));
  CHECK(st.rotation_bounded_steps > 0);  // the case exercises the bound
  CHECK(sl.rotation_bounded_steps < st.rotation_bounded_steps);
  CHECK(missing_from(backbone_contacts(tight_bound), backbone_contacts(loose_bound)) == 0);
  CHECK(missing_from(backbone_contacts(loose_bound), backbone_contacts(tight_bound)) == 0);
  CHECK(loose_bound.solid_fraction() == test::rel(tight_bound.solid_fraction(), 1e-9));
  o.rotation_step_bound = 0.5;  // below the translations' bound: refused
  CHECK_THROWS_AS(NewtonSolver{o}, InputError);
}

TEST_CASE("newton: counting contacts above backbone_threshold <N> frees no grain that carries load") {
  // mu = 0.3, a 20 % compression of a rattler-rich D state: counting contacts by the
  // analyses' threshold (1e-4 <N>) or counting every touching one (0) must give the same
  // unknowns, rattlers and iterations, to the bit, where no grain rests on weak contacts
  // only (a threshold that freed loaded grains would change them). The trace names the
  // grain with the largest residual and its contacts.
  Packing all = fixture("D-n200-seed9-10kPa.gps");
  Packing counted = all;
  NewtonOptions o;
  SolveTarget at = target_pressure(1.2e4);
  std::vector<IterationSummary> trace;
  at.on_iteration = [&](const IterationSummary& it) { trace.push_back(it); };
  const NewtonSummary s0 = NewtonSolver(o).run(all, at);
  at.on_iteration = nullptr;
  o.backbone_threshold = 1e-4;
  const NewtonSummary s1 = NewtonSolver(o).run(counted, at);
  INFO(s0.message);
  CHECK(tight(s0));
  CHECK(s1.iterations == s0.iterations);
  CHECK(s1.rattlers == s0.rattlers);
  CHECK(counted.solid_fraction() == all.solid_fraction());
  // One summary per iterate (each iteration's and the converged one), naming the grain
  // with the largest force residual and its contacts.
  CHECK(static_cast<long>(trace.size()) >= s0.iterations + 1);
  CHECK(std::all_of(trace.begin(), trace.end(), [](const IterationSummary& it) {
    return it.source == IterationSource::Newton && it.worst_force.grain >= 0 &&
           it.worst_force.contacts > 0 && it.worst_moment.grain >= 0;
  }));
  CHECK(std::any_of(trace.begin(), trace.end(), [](const IterationSummary& it) { return it.step_taken; }));
  o.backbone_threshold = 1.0;  // every contact below the mean would be "weak"
  CHECK_THROWS_WITH_AS(NewtonSolver{o}, doctest::Contains("backbone_threshold"), InputError);
  o.backbone_threshold = -1e-4;
  CHECK_THROWS_AS(NewtonSolver{o}, InputError);
}

TEST_CASE("newton: a weak grain that cannot be moved out of contact stays where it was, an unknown") {
  // An FCC lattice (32 grains, overlaps 5e-7 m) with a guest in the octahedral hole at
  // 0.75 A (1, 1, 1), larger than the hole by 5e-10 m: six contacts at N ~ 2e-5 <N>, and
  // no position out of contact. Counted by backbone_threshold = 1e-4 it is a rattler, but
  // freeing fails: it must keep its place and its six contacts and be balanced as an
  // unknown (left pushed into its cage, its unbalanced load stalled Newton at 5e-8).
  Packing p = test::fcc_lattice(2, 1e-3, 0.9995e-3);
  const double A = 0.9995e-3 * std::sqrt(2.0);
  const int g = p.size();  // the guest
  p.position.push_back(0.75 * A * Vec3::Ones() + Vec3(2e-10, 0.0, 0.0));  // off centre
  p.radius.push_back(0.5 * A - 0.5e-3 + 5e-10);
  p.velocity.push_back(Vec3::Zero());
  p.angular_velocity.push_back(Vec3::Zero());
  p.material.friction = 0.3;
  auto touching = [&] {
    const ContactForces f = compute_static_forces(p);
    int c = 0;
    for (std::size_t q = 0; q < f.size(); ++q) c += f.i[q] == g || f.j[q] == g;
    return c;
  };
  REQUIRE(touching() == 6);
  const Vec3 start = p.position[g];
  NewtonOptions o;
  const SolveTarget at = target_pressure(mean_stress(p));
  o.backbone_threshold = 1e-4;
  const NewtonSummary s = NewtonSolver(o).run(p, at);
  INFO(s.message);
  CHECK(tight(s));
  CHECK(s.rattlers == 0);
  CHECK(touching() == 6);
  // Balanced by Newton where it was (its neighbours move too), not pushed around its cage.
  CHECK((p.cell.minimum_image(p.position[g] - start)).norm() < 1e-9);
}

TEST_CASE("newton: a loaded grain on too few contacts is kept, not freed (no jump of the residual)") {
  // A DEM state at eps_F = 1e-2 after a sqrt(10) step (mu = 0): some grains the backbone
  // count calls rattlers still bear a load on nearly coplanar contacts. Keeping them
  // (rattler_load) starts Newton from the residual DEM left. Trying to free them all
  // (rattler_load = inf, the old rule) once threw ~10x that residual onto their
  // neighbours; the push cannot move them out of contact, and free_grain used to leave
  // them where it had pushed them, into other grains. It now puts them back (and Newton
  // keeps them as unknowns), so that rule starts from DEM's residual too.
  Packing start = prepared(Protocol::A, 500, 1e4);
  start.material.friction = 0.0;
  DemOptions d;
  d.pressure = 1e4 * std::sqrt(10.0);
  d.criteria.tol_force = 1e-2;
  d.criteria.tol_energy = 1e-5;
  DemSolver(d).run(start);
  const double dem_residual = static_residual(start, d.pressure).max_force_residual;
  auto first_residual = [&](double rattler_load) {
    Packing p = start;
    NewtonOptions o;
    SolveTarget at = target_pressure(d.pressure);
    o.max_iterations = 1;
    o.allow_unsettled_start = true;
    o.rattler_load = rattler_load;
    double first = -1.0;
    at.on_iteration = [&](const IterationSummary& it) {
      if (it.iteration == 0 && first < 0.0) first = it.residual.max_force_residual;
    };
    NewtonSolver(o).run(p, at);
    REQUIRE(first >= 0.0);  // the first iterate was logged
    return first;
  };
  CAPTURE(dem_residual);
  // (Rattlers with small loads are still freed: their load, < 1 % of the mean force,
  // stays within the residual's order.)
  CHECK(first_residual(1e-2) < 1.5 * dem_residual);
  CHECK(first_residual(1e200) < 1.5 * dem_residual);
}

TEST_CASE("newton: a decompression step P / sqrt(10) from a high pressure opens contacts") {
  Packing p = prepared(Protocol::A, 150, 1e4);
  p.material.friction = 0.3;
  const RelaxSummary up = relax_auto(p, 1e6);
  INFO(up.message);
  REQUIRE(up.equilibrium());
  const auto high = backbone_contacts(p);
  const RelaxSummary s = relax_auto(p, 1e6 / std::sqrt(10.0));
  INFO(s.message);
  CHECK(s.equilibrium());
  CHECK(s.residual.max_force_residual < 1e-10);
  CHECK(missing_from(backbone_contacts(p), high) > 0);  // contacts lost
}

TEST_CASE("newton: a compression step closes new contacts") {
  // Newton alone failed on this step up to commit e775120 (a contact at h -> 0 stalled the
  // line search) and does it since dbb8600 (secant stiffness of opening contacts, shifted
  // preconditioner from the start); auto, the path a user takes, is tested here.
  Packing p = prepared(Protocol::D, 150, 1e4);
  const auto low = backbone_contacts(p);
  const RelaxSummary s = relax_auto(p, 1e4 * std::sqrt(10.0));
  INFO(s.message);
  CHECK(s.equilibrium());
  CHECK(s.residual.max_force_residual < 1e-10);
  CHECK(missing_from(low, backbone_contacts(p)) > 0);  // contacts gained
}

TEST_CASE("newton: a frictionless isostatic packing at kappa ~ 181000") {
  // kappa = (E~/P)^(2/3) = 181000 at P ~ 1 kPa for glass; protocol A gives z* -> 6.
  const Material glass;
  const double P = glass.effective_modulus() / std::pow(181000.0, 1.5);
  Packing p = prepared(Protocol::A, 150, 1e4);
  p.material.friction = 0.0;
  const RelaxSummary s = relax_auto(p, P);  // DEM down to 1 kPa, FIRE (mu = 0), then Newton
  INFO(s.message);
  CHECK(s.equilibrium());
  CHECK(s.minimizer_steps > 0);  // mu = 0: FIRE finishes the rearrangement before Newton
  // The target of issue 4; with plain double positions the round-off floor at this kappa
  // was ~1e-10 P a^2 and this check had to read 1e-9.
  CHECK(s.residual.max_force_residual < 1e-10);
  CHECK(s.residual.stress_error < 1e-10);
  const StateReport r = analyze_state(p, P);
  CHECK(r.kappa == doctest::Approx(181000).epsilon(0.01));
  CHECK(r.z_star == doctest::Approx(6.0).epsilon(0.02));  // isostatic: z* = 2d = 6

  // Far below the round-off floor of double positions, which at this kappa is ~1e-10:
  // (3/2) ulp(L) / h ~ 4e-11 per contact. Double-double positions (Packing::position_fine)
  // and cancellation-free overlaps (Packing::overlap) let Newton go on to ~1e-14.
  const NewtonSummary t = newton(p, P, 1e-13);
  INFO(t.message);
  CHECK(tight(t, 1e-13));
  CHECK(t.round_off_floor < 1e-14);
  CHECK(p.has_fine_positions());
  // What is written is what analyze reads back: the fine section carries the sub-ulp parts.
  std::stringstream file;
  write_native_state(p, file);
  const Packing q = read_native_state(file, "memory");
  const EquilibriumReport back = static_residual(q, P);
  CHECK(back.max_force_residual == test::rel(t.residual.max_force_residual, 1e-6));
  Packing rounded = q;  // the same state without them is back at the floor of doubles
  rounded.position_fine.clear();
  CHECK(static_residual(rounded, P).max_force_residual > 1e-12);
}

TEST_CASE("newton: auto for mu = 0 takes a sqrt(10) step by L-BFGS, FIRE and Newton, without DEM") {
  Packing p = prepared(Protocol::A, 300, 1e4);
  p.material.friction = 0.0;
  Packing q = p;
  const RelaxSummary s = relax_auto(p, 1e4 * std::sqrt(10.0));
  INFO(s.message);
  CHECK(s.equilibrium());
  CHECK(s.dem_steps == 0);
  CHECK(s.minimizer_steps > 0);
  CHECK(s.message.rfind("auto: L-BFGS", 0) == 0);
  CHECK(s.residual.max_force_residual < 1e-10);
  CHECK(s.residual.stress_error < 1e-10);
  // The DEM-first path reaches an equilibrium of the same density (the rearrangement may
  // differ in detail).
  RelaxOptions o;
  o.solver = SolverKind::Auto;
  o.target.pressure = 1e4 * std::sqrt(10.0);
  o.automatic.minimizer_first = false;
  const RelaxSummary d = relax(q, o);
  INFO(d.message);
  CHECK(d.equilibrium());
  CHECK(d.dem_steps > 0);
  CHECK(q.solid_fraction() == test::rel(p.solid_fraction(), 1e-4));
}

TEST_CASE("newton: relax --solver auto from a DEM state at 1e-2 reaches 1e-10") {
  Packing p = prepared(Protocol::D, 150, 1e4);
  const RelaxSummary s = relax_auto(p, 1e5);  // DEM does the step to 1e-2, Newton the rest
  INFO(s.message);
  CHECK(s.equilibrium());
  CHECK(s.dem_steps > 0);
  CHECK(s.newton_attempts >= 1);
  CHECK(s.iterations > 0);
  CHECK(s.residual.max_force_residual < 1e-10);
  CHECK(s.residual.stress_error < 1e-10);
}

TEST_CASE("newton: auto caps every attempt but the last at attempt_iterations") {
  // The case above with one iteration allowed per attempt.
  Packing p = prepared(Protocol::D, 150, 1e4);
  RelaxOptions o;
  o.solver = SolverKind::Auto;
  o.target.pressure = 1e5;
  o.automatic.attempt_iterations = 1;
  int attempts = 0;
  bool converges = true;  // by Newton
  bool skips = false;     // an attempt left out: it would repeat a failed one
  SUBCASE("from DEM at 1e-2, 1e-3, 1e-4") {
    // Attempts 1 and 2 cannot converge in one iteration and hand back to DEM; the last
    // has NewtonOptions::max_iterations and converges.
    attempts = o.automatic.max_attempts;
  }
  SUBCASE("from DEM at 1e-2, 1e-3, then the user's 2e-4") {
    o.target.criteria.tol_force = 2e-4;  // the third attempt's 1e-4 is clamped to it
    attempts = o.automatic.max_attempts;
  }
  SUBCASE("from a DEM state at the user's criteria") {
    // DEM cannot go further before a second attempt, which would start from the same
    // state: the first is the last, keeps max_iterations, and no other is made.
    o.automatic.switch_tol_force = o.target.criteria.tol_force;
    o.automatic.switch_tol_energy = o.target.criteria.tol_energy;
    attempts = 1;
  }
  SUBCASE("from a DEM state a rounding error above the user's criteria") {
    // As a cycle's carried tolerance can be (10 x 3e-5 / 10 = 3.0000000000000004e-5).
    o.automatic.switch_tol_force = std::nextafter(o.target.criteria.tol_force, 1.0);
    o.automatic.switch_tol_energy = std::nextafter(o.target.criteria.tol_energy, 1.0);
    attempts = 1;
  }
  SUBCASE("a capped attempt that failed is not repeated from the same state") {
    // The prepared state already meets 1e-2, 1e-3 and 1e-4: DEM makes no step before any
    // attempt, so the second would start where the first failed. It is skipped; the last
    // (max_iterations) converges.
    o.target.pressure = 1e4;
    attempts = 2;
    skips = true;
  }
  SUBCASE("a last attempt that fails is not repeated") {
    o.automatic.switch_tol_force = o.target.criteria.tol_force;
    o.automatic.switch_tol_energy = o.target.criteria.tol_energy;
    o.newton.max_iterations = 1;  // the last attempt's budget too
    attempts = 1;
    converges = false;
  }
  const RelaxSummary s = relax(p, o);
  INFO(s.message);
  CHECK(s.newton_attempts == attempts);
  if (attempts > 1) CHECK(s.message.find("no convergence in 1 iterations") != std::string::npos);
  CHECK((s.message.find("Newton skipped") != std::string::npos) == skips);
  CHECK(s.equilibrium());
  if (converges) {
    CHECK(s.residual.max_force_residual < 1e-10);  // not DEM's: the last attempt converged
    // The DEM tolerance that attempt started from (clamped to the user's criteria).
    CHECK(s.newton_switch_tol == doctest::Approx(o.target.criteria.tol_force).epsilon(1e-12));
  } else {
    CHECK(s.newton_switch_tol == 0.0);  // DEM finished
    CHECK(s.message.find("to the final criteria") != std::string::npos);
  }
}

TEST_CASE("cycle: a level's auto starts at the switch tolerance carried from the level before") {
  // One notch (retry factor 10) looser than where the level before converged.
  RelaxSummary s;
  s.newton_switch_tol = 1e-4;
  CHECK(next_switch_tolerance(s, 1e-2, 1e-4, 10.0) == doctest::Approx(1e-3));
  s.newton_switch_tol = 1e-3;
  CHECK(next_switch_tolerance(s, 1e-2, 1e-4, 10.0) == doctest::Approx(1e-2));
  s.newton_switch_tol = 0.0;  // no attempt converged: one notch above the user's criteria
  CHECK(next_switch_tolerance(s, 1e-2, 1e-5, 10.0) == doctest::Approx(1e-4));
  s.newton_switch_tol = 1e-2;  // never looser than the default
  CHECK(next_switch_tolerance(s, 1e-2, 1e-4, 10.0) == 1e-2);
  // run_level hands it to auto's first DEM stage.
  Packing p = prepared(Protocol::D, 150, 1e4);
  CycleOptions c;
  c.solver = SolverKind::Auto;
  const CycleLevel level{1, Branch::Up, 1e4 * std::sqrt(10.0)};
  Packing q = p;
  const LevelOutcome carried = run_level(q, level, c, 1e-3);
  INFO(carried.summary.message);
  CHECK(carried.summary.message.find("to eps_F = 0.001") != std::string::npos);
  CHECK(carried.summary.message.find("to eps_F = 0.01") == std::string::npos);
  CHECK(carried.summary.equilibrium());
  q = p;
  const LevelOutcome fresh = run_level(q, level, c);
  INFO(fresh.summary.message);
  CHECK(fresh.summary.message.find("to eps_F = 0.01") != std::string::npos);
}

TEST_CASE("newton: a residual that grows past divergence_ratio times its start ends the attempt as not settled") {
  // D, n = 150 (seed 4), sqrt(10) decompression from the prepared state, Newton alone:
  // contacts open and the network rearranges; the residual climbs from 0.80 to 1.1-1.24
  // P a^2 within 5-7 iterations (where exactly depends on the BLAS kernels' round-off:
  // OpenBLAS's Haswell and Zen kernels part there). divergence_ratio 1.3 says "not
  // settled" then; the default (10) lets it go on to the other limits. The settle rule
  // is pushed back to 20 iterations so that only the growth rule can end it early.
  Packing p = fixture("D-n150-seed4-10kPa.gps");
  NewtonOptions o;
  const SolveTarget at = target_pressure(1e4 / std::sqrt(10.0));
  o.settle_iterations = 20;
  Packing q = p;
  const NewtonSummary loose = NewtonSolver(o).run(q, at);
  q = p;
  o.divergence_ratio = 1.3;
  const NewtonSummary strict = NewtonSolver(o).run(q, at);
  INFO(loose.message);
  INFO(strict.message);
  CHECK_FALSE(strict.equilibrium());
  CHECK(strict.not_settled);
  CHECK(strict.message.find("not settled") != std::string::npos);
  CHECK(strict.iterations < o.settle_iterations);
  CHECK(strict.residual.max_force_residual > 1.3 * 0.80);
  CHECK(loose.iterations > strict.iterations);
}
