// Bounds of a contact force over the admissible force networks of a frozen contact network
// (solvers/network/force_bounds.hpp): a lattice whose admissible set is known by hand, and
// a disordered packing whose own forces must lie inside its bounds.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "approx.hpp"
#include "contact/static_forces.hpp"
#include "io/state_io.hpp"
#include "lattice.hpp"
#include "model/errors.hpp"
#include "network/force_bounds.hpp"

using namespace granpack;
using test::rel;

namespace {

constexpr double kDiameter = 1e-3;

// Simple cubic lattice, m^3 grains at spacing 0.999 a: 3 m^3 contacts.
Packing simple_cubic(int m, double friction) {
  return test::simple_cubic_lattice(m, kDiameter, 0.999 * kDiameter, friction);
}

// The D packing of tests/data (n = 150, 10 kPa) and its first k backbone contacts.
Packing d_packing() {
  return read_state(std::string(GRANPACK_TEST_DATA) + "/D-n150-seed4-10kPa.gps");
}
std::vector<int> first_backbone_contacts(const Packing& p, const ContactForces& f, std::size_t k) {
  const Backbone bb = find_backbone(p, f);
  std::vector<int> some;
  for (std::size_t c = 0; c < f.size() && some.size() < k; ++c)
    if (bb.contact_active[c]) some.push_back(static_cast<int>(c));
  return some;
}

}  // namespace

TEST_CASE(
    "force bounds: a frictionless simple cubic line may carry all of its direction's stress") {
  // Each line of contacts along x carries one force N_L (its grains' balance), and
  // sigma_xx = (1/V) sum N d = P over the m^3 x-contacts: sum over the m^2 lines of N_L is
  // P V / (m d) = m^2 N0, N0 = P d^2 the lattice's own force. So N of a contact ranges over
  // [0, m^2 N0]: zero when the other lines carry everything, m^2 N0 when it carries alone.
  const int m = 3;
  const Packing p = simple_cubic(m, 0.0);
  const ContactForces f = compute_static_forces(p);
  const ForceBounds b = contact_force_bounds(p, f, {0, 5});
  REQUIRE(b.bounds.size() == 2);
  for (const ContactForceBound& c : b.bounds) {
    CAPTURE(c.contact);
    CHECK(c.solved);
    CHECK(c.actual == rel(f.normal_force[0], 1e-12));
    CHECK(c.lower == doctest::Approx(0.0).epsilon(1e-6).scale(c.actual));
    CHECK(c.upper == rel(m * m * c.actual, 1e-6));
    CHECK(c.lower_certified <= c.lower + 1e-9 * c.actual);
    CHECK(c.lower_certified >= -1e-6 * c.actual);
    CHECK(c.upper_certified == rel(m * m * c.actual, 1e-6));
  }
}

TEST_CASE("force bounds: the certificates hold when Ipopt is stopped early") {
  // With 1 to 4 iterations Ipopt's multipliers are far from dual feasible: the certificate
  // is then b.y minus its correction (3 max_c d_c / w_c) or the trivial range [0, 3 / w],
  // and must still bracket the lattice's exact bounds [0, m^2 N0] (test above).
  const int m = 3;
  for (double mu : {0.0, 0.3}) {
    const Packing p = simple_cubic(m, mu);
    const ContactForces f = compute_static_forces(p);
    for (int iterations = 1; iterations <= 4; ++iterations) {
      CAPTURE(mu);
      CAPTURE(iterations);
      ForceBoundsOptions o;
      o.max_iterations = iterations;
      const ForceBounds b = contact_force_bounds(p, f, {0}, o);
      const ContactForceBound& c = b.bounds[0];
      CHECK(c.lower_certified <= 1e-9 * c.actual);
      CHECK(c.upper_certified >= m * m * c.actual * (1.0 - 1e-9));
      CHECK(c.upper_certified <=
            3.0 * p.cell.volume() * b.pressure / f.branch[0].norm() * (1.0 + 1e-12));
    }
  }
}

TEST_CASE("force bounds: a D packing's own forces lie within their bounds") {
  const Packing p = d_packing();
  const ContactForces f = compute_static_forces(p);
  const std::vector<int> some = first_backbone_contacts(p, f, 2);
  const ForceBounds b = contact_force_bounds(p, f, some);
  for (const ContactForceBound& c : b.bounds) {
    CAPTURE(c.contact);
    CHECK(c.solved);
    CHECK(c.lower >= -1e-6 * b.mean_force);
    CHECK(c.lower <= c.actual * (1.0 + 1e-4));
    CHECK(c.upper >= c.actual * (1.0 - 1e-4));
    CHECK(c.upper > c.lower);  // h = 132 self-stresses: the geometry leaves room
    // Certified by weak duality: min >= lower_certified, max <= upper_certified, and the
    // two sides meet (they did not with the squared cone: contact 0 below).
    CHECK(c.lower_certified <= c.lower + 1e-9 * b.mean_force);
    CHECK(c.upper_certified >= c.upper - 1e-9 * b.mean_force);
    CHECK(c.lower - c.lower_certified < 1e-5 * b.mean_force);
    CHECK(c.upper_certified - c.upper < 1e-5 * b.mean_force);
  }
  // Contact 0's max, where the squared cone stopped at 2.5416 <N> (a contact of the optimum
  // at the apex, another outside its cone by 0.3 %): a 128-gon around each cone and one
  // inside it (linear programs in generator form, Ipopt, 2026-12-20) bracket it in
  // [2.546140, 2.547972] <N>.
  REQUIRE(b.bounds[0].contact == 0);
  CHECK(b.bounds[0].solved);
  CHECK(b.bounds[0].upper / b.mean_force >= 2.546140);
  CHECK(b.bounds[0].upper / b.mean_force <= 2.547972);
  CHECK(b.bounds[0].upper_certified / b.mean_force <= 2.547972);
  // Contact 128 against an independent bracket (review of 2026-12-20: the same admissible
  // set built apart, each cone replaced by a 128-gon inside and outside it, solved as LPs
  // with HiGHS): min in [0.235088, 0.236351] <N>, max in [3.511728, 3.513163] <N>. Without
  // the cones the max is 15.5 <N>, without the moment rows 11.3 <N>.
  const ForceBounds c128 = contact_force_bounds(p, f, {128});
  REQUIRE(c128.bounds.size() == 1);
  CHECK(c128.bounds[0].lower / c128.mean_force >= 0.2350);
  CHECK(c128.bounds[0].lower / c128.mean_force <= 0.2364);
  CHECK(c128.bounds[0].upper / c128.mean_force >= 3.5117);
  CHECK(c128.bounds[0].upper / c128.mean_force <= 3.5132);
  CHECK(c128.bounds[0].lower_certified / c128.mean_force >= 0.2350);
  CHECK(c128.bounds[0].upper_certified / c128.mean_force <= 3.5132);
  // Contact 280, whose max the hyperbolic cone alone did not reach (2.9665 <N>, certificate
  // 320 <N>; review of 2026-12-20): the review's 128-gon LPs (HiGHS) bracket it in
  // [2.995843, 2.997412] <N>. The squared cone, tried first, closes it.
  const ForceBounds c280 = contact_force_bounds(p, f, {280});
  CHECK(c280.bounds[0].solved);
  CHECK(c280.bounds[0].upper / c280.mean_force >= 2.995843);
  CHECK(c280.bounds[0].upper_certified / c280.mean_force <= 2.997412);

  // A contact below the backbone's force threshold is not in the network (every touching
  // pair of this state carries force: a threshold of half the mean leaves some out).
  ForceBoundsOptions strict;
  strict.backbone.relative_threshold = 0.5;
  const Backbone sb = find_backbone(f, p.size(), p.material.friction, strict.backbone);
  int outside = -1;
  for (std::size_t c = 0; c < f.size(); ++c)
    if (!sb.contact_active[c]) outside = static_cast<int>(c);
  REQUIRE(outside >= 0);
  CHECK_THROWS_WITH_AS(contact_force_bounds(p, f, {outside}, strict),
                       doctest::Contains("not a backbone contact"), InputError);
}

TEST_CASE("force bounds: an interrupt stops them where they are, the finished bounds kept") {
  const Packing p = d_packing();
  const ContactForces f = compute_static_forces(p);
  const std::vector<int> some = first_backbone_contacts(p, f, 3);
  // Stopped during the first solve: nothing bounded.
  int polls = 0;
  ForceBoundsOptions o;
  o.interrupted = [&polls] { return ++polls > 3; };
  const ForceBounds none = contact_force_bounds(p, f, some, o);
  CHECK(none.interrupted);
  CHECK(none.bounds.empty());
  CHECK(polls == 4);  // Ipopt asked once more and stopped at once
  // Stopped once the first contact is done (its log line): that bound kept and the same
  // as an uninterrupted run's, the other two not reported.
  bool first_done = false;
  std::vector<std::string> lines;
  o.interrupted = [&first_done] { return first_done; };
  o.log = [&](const std::string& line) {
    lines.push_back(line);
    if (line.rfind("force bounds: contact", 0) == 0) first_done = true;
  };
  const ForceBounds one = contact_force_bounds(p, f, some, o);
  CHECK(one.interrupted);
  REQUIRE(one.bounds.size() == 1);
  const ForceBounds full = contact_force_bounds(p, f, {some[0]});
  CHECK(!full.interrupted);
  CHECK(one.bounds[0].lower == full.bounds[0].lower);
  CHECK(one.bounds[0].upper == full.bounds[0].upper);
  CHECK(one.bounds[0].solved == full.bounds[0].solved);
  // The log: a line per Ipopt attempt, then the contact's, then the interrupted attempt.
  REQUIRE(lines.size() >= 4);
  CHECK(lines[0].find("min of column") != std::string::npos);
  CHECK(lines[lines.size() - 2].find("(1 of 3)") != std::string::npos);
  CHECK(lines.back().find("(interrupted)") != std::string::npos);
}
