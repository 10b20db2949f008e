// Preparation procedures A, B, C, D (solvers/protocol/preparation) at small n: each reaches
// equilibrium and lands in a plausible range of Table I (n = 200 fluctuates far more than
// the paper's 4000 beads, so the bounds are wide; the orderings are the real checks).
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "analysis/bond_order.hpp"
#include "analysis/state_report.hpp"
#include "approx.hpp"
#include "lattice.hpp"
#include "model/errors.hpp"
#include "protocol/preparation.hpp"

using namespace granpack;
using granpack::test::rel;

namespace {

struct Prepared {
  StateReport report;
  double friction = 0;
  bool equilibrium = false;
};

PreparationOptions small(Protocol protocol, double pressure, int n = 200, int seed = 7) {
  PreparationOptions o;
  o.protocol = protocol;
  o.gas.n = n;
  o.gas.seed = seed;
  o.pressure = pressure;
  return o;
}

Prepared summarise(const PreparationResult& r, Protocol protocol, double pressure) {
  Prepared p;
  p.equilibrium = r.summary.equilibrium();
  p.friction = r.packing.material.friction;
  p.report = analyze_state(r.packing, pressure, {}, &r.summary.residual);
  MESSAGE(to_string(protocol), ": phi ", p.report.phi, " z* ", p.report.z_star, " x0 ",
          p.report.x0, " steps ", r.summary.steps, " stages ", r.stages);
  return p;
}

Prepared prepare_small(Protocol protocol, double pressure) {
  return summarise(prepare(small(protocol, pressure)), protocol, pressure);
}

// Tap 1 of `o` on the A state `a`, interrupted at the first progress poll after the
// checkpoint callback has seen a stage for which `stop_at` holds (progress and checkpoints
// at every check interval); every stage seen goes to `seen` too. The resume point it left.
PreparationResume interrupted_tap(const Packing& a, const PreparationOptions& o,
                                  const std::function<bool(const PreparationStage&)>& stop_at,
                                  std::vector<PreparationStage>* seen = nullptr) {
  PreparationOptions stop = o;
  stop.dem.progress_seconds = 1e-9;
  stop.dem.checkpoint_seconds = 1e-9;
  bool hit = false;
  stop.checkpoint = [&](const PreparationResume& c) {
    hit = hit || stop_at(c.stage);
    if (seen) seen->push_back(c.stage);
  };
  stop.dem.interrupted = [&] { return hit; };
  PreparationResume r{a, {}, 0, 0.0};
  r.stage.tap = 1;
  DemSummary summary;
  vibrate(r.packing, stop, summary, &r.stage);
  REQUIRE(summary.termination == Termination::Interrupted);
  r.steps = summary.steps;
  return r;
}

}  // namespace

TEST_CASE("protocol: A, C, D at n = 200: C nearly as dense as A, as poorly coordinated as D") {
  // C taps the A state itself, as prepare() does for protocol C (saves one assembly).
  PreparationResult a = prepare(small(Protocol::A, 1e4));
  const Prepared A = summarise(a, Protocol::A, 1e4);
  REQUIRE(A.equilibrium);
  a.stages += vibrate(a.packing, small(Protocol::C, 1e4), a.summary);
  const Prepared C = summarise(a, Protocol::C, 1e4);
  const Prepared D = prepare_small(Protocol::D, 1e4);
  REQUIRE(A.equilibrium);
  REQUIRE(C.equilibrium);
  REQUIRE(D.equilibrium);
  // The assembling friction stays with the state (cycle --mu sets 0.3 afterwards).
  CHECK(A.friction == 0.0);
  CHECK(C.friction == 0.3);
  CHECK(D.friction == 0.3);
  // Table I: A 0.637 / 6.07, C 0.635 / 4.56, D 0.592 / 4.55.
  CHECK(A.report.phi > 0.62);
  CHECK(A.report.phi < 0.65);
  CHECK(A.report.z_star > 5.8);
  CHECK(A.report.z_star < 6.3);
  CHECK(D.report.phi > 0.56);
  CHECK(D.report.phi < 0.61);
  CHECK(D.report.z_star > 4.2);
  CHECK(D.report.z_star < 4.9);
  CHECK(C.report.phi > D.report.phi + 0.02);  // C denser than D
  CHECK(C.report.phi < A.report.phi + 1e-3);  // taps do not compact beyond RCP
  CHECK(C.report.phi > A.report.phi - 0.01);  // ... and nearly keep its density
  CHECK(A.report.z_star > C.report.z_star + 0.8);  // A more coordinated than C
  CHECK(C.report.z_star < 5.0);
  CHECK(C.report.x0 > 0.03);  // many rattlers, like D
}

TEST_CASE("protocol: B at n = 150 (mu0 = 0.02) lies between A and D") {
  // The paper assembles B at 1 kPa; 10 kPa here converges in fewer steps.
  const Prepared B = summarise(prepare(small(Protocol::B, 1e4, 150, 1)), Protocol::B, 1e4);
  REQUIRE(B.equilibrium);
  CHECK(B.friction == 0.02);
  // Table I: Phi 0.627, z* 5.80 (n = 150: Phi ~ 0.612, z* ~ 5.7); friction is barely
  // mobilised (M1, M2 <= mu0).
  CHECK(B.report.phi > 0.60);
  CHECK(B.report.phi < 0.645);
  CHECK(B.report.z_star > 5.2);
  CHECK(B.report.z_star < 6.2);
  CHECK(B.report.forces.M1 <= 0.02 + 1e-9);
  CHECK(B.report.forces.M2 <= 0.02 + 1e-9);
  CHECK(B.report.forces.M2 > 0.0);
}

TEST_CASE("protocol: a tap dilates homogeneously and agitates with zero momentum") {
  Packing p = test::fcc_lattice(3, 1e-3, 0.999e-3);
  p.contacts.push_back(0, 1, Vec3(1, 0, 0), Vec3(0, 1, 0), 1e-6);
  const double phi0 = p.solid_fraction();
  const Vec3 x5 = p.position[5];
  const double P = 1e4, agitation = 0.02;
  dilate_and_agitate(p, 1e-3, agitation, P, 42);
  CHECK(p.solid_fraction() == rel(phi0 / std::pow(1.001, 3), 1e-12));
  CHECK((p.position[5] - 1.001 * x5).norm() < 1e-15);
  CHECK(p.contacts.size() == 0);
  Vec3 momentum = Vec3::Zero();
  double v2 = 0.0;
  for (int k = 0; k < p.size(); ++k) {
    momentum += p.mass(k) * p.velocity[k];
    v2 += p.velocity[k].squaredNorm();
    CHECK(p.angular_velocity[k].norm() == 0.0);
  }
  const double a = p.mean_diameter();
  const double v_unit = std::sqrt(a * a * a * P / p.mean_mass());  // m/s: ~ sqrt(P / rho)
  CHECK(momentum.norm() < 1e-12 * p.mean_mass() * v_unit);
  // rms speed agitation * sqrt(a^3 P/m), to sampling error (108 grains: ~10 %).
  CHECK(std::sqrt(v2 / p.size()) == rel(agitation * v_unit, 0.2));
  // Same seed, same velocities.
  Packing q = test::fcc_lattice(3, 1e-3, 0.999e-3);
  dilate_and_agitate(q, 1e-3, agitation, P, 42);
  CHECK(q.velocity[7].x() == p.velocity[7].x() + 0.0);
}

TEST_CASE("protocol: the RSA gas keeps its bits (every state assembled from it depends on them)") {
  // Positions of grains 0, 250, 499 of the RSA gas n = 500, seed 1, Phi0 = 0.35 (the default
  // until the gas at 0.45), as written by the code before the Monte Carlo growth was added
  // (23fe7d1^).
  GasOptions o;
  o.n = 500;
  o.seed = 1;
  o.solid_fraction = 0.35;
  const Packing g = make_granular_gas(o);
  CHECK(g.position[0] == Vec3(0.005669975851300366, 0.0073503881939231755, 0.0071722321048176864));
  CHECK(g.position[250] ==
        Vec3(0.0036552647679814494, 0.0079778874673533673, 0.0030925985543145238));
  CHECK(g.position[499] == Vec3(0.008532697487863998, 0.00374036111403822, 0.0046475881504859226));
}

TEST_CASE("protocol: a dense gas (Monte Carlo growth) has no overlap, is at rest, has no crystal") {
  struct Case {
    double phi, polydispersity;
  };
  for (const Case c : {Case{0.45, 0.0}, Case{0.52, 0.0}, Case{0.55, 0.0}, Case{0.50, 0.3}}) {
    GasOptions o;
    o.n = 500;
    o.solid_fraction = c.phi;
    o.polydispersity = c.polydispersity;
    o.seed = 3;
    const Packing g = make_granular_gas(o);
    CHECK(g.solid_fraction() == rel(c.phi, 1e-12));
    double closest = 1e9;  // min centre distance / (R_i + R_j), all pairs
    for (int i = 0; i < g.size(); ++i)
      for (int j = i + 1; j < g.size(); ++j)
        closest = std::min(closest, g.cell.minimum_image(g.position[j] - g.position[i]).norm() /
                                        (g.radius[i] + g.radius[j]));
    CHECK(closest >= 1.0 + 1e-9 * (1.0 - 1e-6));  // grown to 1 + 1e-9: no overlap, with margin
    for (int i = 0; i < g.size(); ++i) CHECK(g.velocity[i].norm() == 0.0);  // at rest
    const BondOrder b = bond_order(g);
    MESSAGE("gas at ", c.phi, " (polydispersity ", c.polydispersity, "): Q6 ", b.Q6,
            ", crystal-like ", b.crystal_fraction, ", closest ", closest);
    CHECK(b.Q6 < 0.08);  // random: 0.03-0.05 at n = 500; an FCC crystal 0.57
    CHECK(b.crystal_fraction < 0.02);
    const Packing again = make_granular_gas(o);  // the same seed, the same bits
    CHECK(again.position[123] == g.position[123]);
  }
  GasOptions too_dense;
  too_dense.solid_fraction = 0.56;
  CHECK_THROWS_WITH_AS(make_granular_gas(too_dense), doctest::Contains("GasOptions::phi0 = 0.56"),
                       InputError);
  GasOptions tiny;  // 16 grains jam near 0.53: the growth stalls and says what to do
  tiny.n = 16;
  tiny.solid_fraction = 0.55;
  CHECK_THROWS_WITH_AS(make_granular_gas(tiny), doctest::Contains("raise --n"), InputError);
}

TEST_CASE("protocol: options are validated") {
  CHECK(protocol_from_string("c") == Protocol::C);
  CHECK(to_string(Protocol::B) == "B");
  CHECK_THROWS_AS(protocol_from_string("E"), InputError);
  PreparationOptions o;
  o.protocol = Protocol::C;
  CHECK_NOTHROW(o.validate());
  o.vibration.dilation = 0.0;
  CHECK_THROWS_WITH_AS(o.validate(), doctest::Contains("dilation"), InputError);
  o.vibration = VibrationOptions{};
  o.vibration.taps = 0;
  CHECK_THROWS_WITH_AS(o.validate(), doctest::Contains("taps"), InputError);
  o = PreparationOptions{};
  o.friction_b = -1.0;
  CHECK_THROWS_AS(o.validate(), InputError);
}

TEST_CASE("protocol: a preparation stopped by its step budget resumes from its state or a checkpoint") {
  PreparationOptions o = small(Protocol::D, 1e4, 80, 3);
  const PreparationResult whole = prepare(o);
  REQUIRE(whole.summary.equilibrium());

  o.dem.max_steps = whole.summary.steps / 3;
  o.dem.checkpoint_seconds = 1e-9;  // a checkpoint every check interval
  std::vector<PreparationResume> checkpoints;
  o.checkpoint = [&](const PreparationResume& c) { checkpoints.push_back(c); };
  const PreparationResult part = prepare(o);
  REQUIRE(part.summary.termination == Termination::NoConvergence);
  CHECK(part.summary.steps == o.dem.max_steps);
  CHECK(part.stage.tap == 0);
  CHECK(part.stage.phase == PreparationStage::Phase::Recompression);
  REQUIRE(checkpoints.size() > 10);
  const PreparationResume& last = checkpoints.back();
  CHECK(last.steps <= o.dem.max_steps);
  CHECK(last.steps > o.dem.max_steps - 2 * o.dem.check_interval);
  for (int k = 0; k < last.packing.size(); ++k)  // checkpoints hold wrapped positions
    REQUIRE(last.packing.cell.wrap(last.packing.position[k]) == last.packing.position[k]);

  o.dem.max_steps = DemOptions{}.max_steps;
  const PreparationResume from_state{part.packing, part.stage, part.summary.steps,
                                     part.summary.wall_seconds};
  for (const PreparationResume* from : {&from_state, &last}) {
    // The first checkpoint of the resumed run: it went on from the state, in its stage.
    // (Not its step count to the end: that of a loose packing's creep varies by 3x from
    // one round-off to another, 2026-12-18.)
    std::vector<PreparationResume> first;
    o.checkpoint = [&](const PreparationResume& c) {
      if (first.empty()) first.push_back(c);
    };
    const PreparationResult r = prepare(o, from);
    REQUIRE(r.summary.equilibrium());
    CHECK(r.stages == 1);
    CHECK(r.summary.steps > from->steps);  // the steps before the resume are counted
    REQUIRE(first.size() == 1);
    CHECK(first[0].steps > from->steps);
    CHECK(first[0].steps <= from->steps + o.dem.check_interval);
    CHECK(first[0].stage.phase == from->stage.phase);
    CHECK(first[0].stage.tap == from->stage.tap);
    CHECK(first[0].packing.solid_fraction() == test::rel(from->packing.solid_fraction(), 1e-3));
    // Same trajectory up to round-off (summation order after the list rebuild): the
    // same loose packing, not the same bits.
    const StateReport a = analyze_state(whole.packing, 1e4), b = analyze_state(r.packing, 1e4);
    MESSAGE("phi ", a.phi, " / ", b.phi, "  z* ", a.z_star, " / ", b.z_star, "  steps ",
            whole.summary.steps, " / ", r.summary.steps);
    CHECK(std::abs(a.phi - b.phi) < 0.01);
    CHECK(std::abs(a.z_star - b.z_star) < 0.3);
  }
}

TEST_CASE("protocol: C interrupted in its tap's recompression resumes there without a second tap") {
  const PreparationOptions o = small(Protocol::C, 1e4, 100, 5);
  PreparationResult a = prepare(small(Protocol::A, 1e4, 100, 5));  // the state C taps
  REQUIRE(a.summary.equilibrium());
  Packing whole = a.packing;
  DemSummary whole_summary;
  REQUIRE(vibrate(whole, o, whole_summary) == 1);
  REQUIRE(whole_summary.equilibrium());

  // Interrupted at the first poll of tap 1's recompression.
  std::vector<PreparationStage> seen;
  const PreparationResume from =
      interrupted_tap(a.packing, o, [](const PreparationStage& st) { return st.tap == 1; }, &seen);
  CHECK(from.stage.tap == 1);
  CHECK(from.stage.phase == PreparationStage::Phase::Recompression);
  REQUIRE(!seen.empty());  // the tap's start is a checkpoint of its own
  CHECK(seen.front().tap == 1);
  CHECK(seen.front().phase == PreparationStage::Phase::Start);

  {  // A few steps only: the cell has not been dilated again (a tap moves it by 1e-3).
    PreparationOptions few = o;
    few.dem.max_steps = 10;
    const PreparationResult r10 = prepare(few, &from);
    CHECK(r10.stages == 1);
    // Under I <= 1e-2 ten steps move the cell by ~5e-5 at most.
    for (int q = 0; q < 3; ++q) {
      MESSAGE("cell change in 10 steps ", r10.packing.cell.length[q] / from.packing.cell.length[q] - 1);
      CHECK(r10.packing.cell.length[q] == rel(from.packing.cell.length[q], 1e-4));
    }
  }
  const PreparationResult r = prepare(o, &from);
  REQUIRE(r.summary.equilibrium());
  CHECK(r.stages == 1);  // the recompression only
  const StateReport w = analyze_state(whole, 1e4), b = analyze_state(r.packing, 1e4);
  MESSAGE("C phi ", w.phi, " / ", b.phi, "  z* ", w.z_star, " / ", b.z_star, "  steps ",
          whole_summary.steps, " / ", r.summary.steps);
  // The resumed tap ends on the uninterrupted one's density (the rearrangement after the
  // shake is chaotic: contacts and step counts differ).
  CHECK(std::abs(w.phi - b.phi) < 1e-3);
  CHECK(std::abs(w.z_star - b.z_star) < 0.3);

  PreparationResume bad = from;
  bad.stage.tap = 2;
  CHECK_THROWS_AS(prepare(o, &bad), InputError);
  bad.stage.tap = 1;
  CHECK_THROWS_AS(prepare(small(Protocol::D, 1e4, 100, 5), &bad), InputError);
}

TEST_CASE("protocol: C interrupted in its free agitation resumes the agitation where it stopped") {
  PreparationOptions o = small(Protocol::C, 1e4, 100, 5);
  o.vibration.agitation_time = 3.0;  // in sqrt(m/(aP)): a few hundred free steps
  PreparationResult a = prepare(small(Protocol::A, 1e4, 100, 5));
  REQUIRE(a.summary.equilibrium());
  Packing whole = a.packing;
  DemSummary whole_summary;
  PreparationStage whole_stage;
  whole_stage.tap = 1;
  REQUIRE(vibrate(whole, o, whole_summary, &whole_stage) == 1);
  REQUIRE(whole_summary.equilibrium());
  const long agitation_steps = whole_stage.agitation_steps;
  REQUIRE(agitation_steps > 100);

  const PreparationResume from = interrupted_tap(a.packing, o, [](const PreparationStage& st) {
    return st.phase == PreparationStage::Phase::Agitation;
  });
  REQUIRE(from.stage.phase == PreparationStage::Phase::Agitation);
  CHECK(from.stage.agitation_steps > 0);
  CHECK(from.stage.agitation_steps < agitation_steps);

  const PreparationResult r = prepare(o, &from);
  REQUIRE(r.summary.equilibrium());
  CHECK(r.stage.agitation_steps == agitation_steps);  // the rest of the agitation, no more
  CHECK(r.stages == 1);
}

TEST_CASE("protocol: C's free agitation runs at its own mu, the recompression at the tap's") {
  PreparationOptions o = small(Protocol::C, 1e4, 100, 5);
  o.vibration.agitation_time = 3.0;  // in sqrt(m/(aP)): a few hundred free steps
  o.vibration.agitation_friction = 0.0;
  o.dem.checkpoint_seconds = 1e-9;  // a checkpoint at every check interval
  std::vector<double> agitation_mu, recompression_mu;
  o.checkpoint = [&](const PreparationResume& c) {
    if (c.stage.phase == PreparationStage::Phase::Agitation)
      agitation_mu.push_back(c.packing.material.friction);
    if (c.stage.phase == PreparationStage::Phase::Recompression)
      recompression_mu.push_back(c.packing.material.friction);
  };
  PreparationResult a = prepare(small(Protocol::A, 1e4, 100, 5));
  REQUIRE(a.summary.equilibrium());
  Packing lubricated = a.packing;
  DemSummary s1;
  REQUIRE(vibrate(lubricated, o, s1) == 1);
  REQUIRE(s1.equilibrium());
  REQUIRE_FALSE(agitation_mu.empty());
  REQUIRE_FALSE(recompression_mu.empty());
  for (double mu : agitation_mu) CHECK(mu == 0.0);
  for (double mu : recompression_mu) CHECK(mu == 0.3);
  CHECK(lubricated.material.friction == 0.3);

  // The same tap with the agitation at the tap's mu (the default) is another trajectory.
  PreparationOptions same = o;
  same.vibration.agitation_friction = -1.0;
  same.checkpoint = nullptr;
  Packing rough = a.packing;
  DemSummary s2;
  REQUIRE(vibrate(rough, same, s2) == 1);
  CHECK(rough.position[0] != lubricated.position[0]);

  PreparationOptions bad = o;
  bad.vibration.agitation_friction = 20.0;
  CHECK_THROWS_WITH_AS(bad.validate(), doctest::Contains("agitation_mu"), InputError);
}
