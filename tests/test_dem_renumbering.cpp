// The DEM's Morton renumbering of the grains (dem/grain_order.hpp): the same physics as
// the user's order, to round-off, and the user's numbering in every state handed back.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "contact/contact_renumbering.hpp"
#include "dem/dem_solver.hpp"
#include "dem/grain_order.hpp"
#include "io/state_io.hpp"
#include "approx.hpp"
#include "io_support.hpp"

using namespace granpack;
using granpack::test::rel;

TEST_CASE("dem renumbering: the Morton order visits the octants of the cell in Z order") {
  // Eight grains at the centres of the cell's octants, listed in reverse Z order: the
  // curve takes x as its lowest bit, then y, then z.
  Cell cell;
  cell.length = Vec3(2.0, 3.0, 4.0);
  std::vector<Vec3> x;
  for (int code = 7; code >= 0; --code)
    x.emplace_back(0.5 + (code & 1), 0.75 + 1.5 * ((code >> 1) & 1), 1.0 + 2.0 * (code >> 2));
  x[0] += Vec3(2.0, -3.0, 8.0);  // folded into the cell first: whole periods change nothing
  const std::vector<int> order = morton_order(x, cell);
  REQUIRE(order.size() == 8);
  for (int k = 0; k < 8; ++k) CHECK(order[k] == 7 - k);
  CHECK(inverse_permutation(order)[order[3]] == 3);
}

TEST_CASE("dem renumbering: a contact row whose grains swap order flips its force and normal") {
  ContactStore c;
  c.push_back(0, 2, Vec3(1, 2, 3), Vec3(0, 0, 1), 1e-6);
  c.push_back(1, 2, Vec3(4, 5, 6), Vec3(1, 0, 0), 2e-6);
  renumber_contacts(c, {2, 0, 1});  // 0 -> 2, 1 -> 0, 2 -> 1
  REQUIRE(c.size() == 2);
  // (1, 2) -> (0, 1): the order kept. (0, 2) -> (2, 1): swapped into (1, 2), T and n negated.
  CHECK((c.i[0] == 0 && c.j[0] == 1));
  CHECK(c.tangential_force[0] == Vec3(4, 5, 6));
  CHECK(c.overlap[0] == 2e-6);
  CHECK((c.i[1] == 1 && c.j[1] == 2));
  CHECK(c.tangential_force[1] == Vec3(-1, -2, -3));
  CHECK(c.normal[1] == Vec3(0, 0, -1));
  CHECK(c.overlap[1] == 1e-6);
}

TEST_CASE("dem renumbering: the same physics as the user's order, and the user's grains written back") {
  // A D state (mu = 0.3) loaded to twice its pressure, with a skin small enough that the
  // pair list is rebuilt (and the grains renumbered) several times while it moves. Each
  // grain's radius is tagged (1 + 1e-9 k): a grain handed back under another number
  // would show it to the last bit.
  Packing start = read_state(std::string(GRANPACK_TEST_DATA) + "/D-n150-seed4-10kPa.gps");
  for (int k = 0; k < start.size(); ++k) start.radius[k] *= 1.0 + 1e-9 * k;
  const double a = start.mean_diameter();
  auto run = [&](int renumber_min_grains, DemSummary& s) {
    Packing p = start;
    DemOptions o;
    o.pressure = 2e4;
    o.max_steps = 1500;
    o.skin = 1e-4;
    o.renumber_min_grains = renumber_min_grains;
    s = DemSolver(o).run(p);
    return p;
  };
  DemSummary s_user, s_morton;
  const Packing user = run(0, s_user), morton = run(1, s_morton);
  REQUIRE(s_morton.rebuilds >= 3);
  CHECK(s_morton.rebuilds == s_user.rebuilds);

  // The user's numbering: each grain's tag back where it was, its position where the
  // unrenumbered run put it (grains move far less than their spacing).
  test_io::TempDir dir("renumbering");
  write_state(morton, dir.file("morton.gps"));
  const Packing written = read_state(dir.file("morton.gps"));
  REQUIRE(written.size() == start.size());
  double dx = 0.0;
  for (int k = 0; k < start.size(); ++k) {
    CHECK(written.radius[k] == start.radius[k]);
    CHECK(morton.radius[k] == start.radius[k]);
    dx = std::max({dx, (morton.position[k] - user.position[k]).norm(),
                   (written.position[k] - user.position[k]).norm()});
  }
  // Round-off (sums in another order) only, at every grain: and not none, or the
  // renumbering did not run.
  CHECK(dx > 0.0);
  CHECK(dx < 1e-10 * a);
  CHECK(morton.solid_fraction() == rel(user.solid_fraction(), 1e-12));

  // The same contacts, under the user's numbers, with the same forces.
  REQUIRE(morton.contacts.size() == user.contacts.size());
  REQUIRE(written.contacts.size() == user.contacts.size());
  double t_max = 0.0, dt = 0.0;
  for (std::size_t c = 0; c < user.contacts.size(); ++c) {
    CHECK((morton.contacts.i[c] == user.contacts.i[c] && morton.contacts.j[c] == user.contacts.j[c]));
    t_max = std::max(t_max, user.contacts.tangential_force[c].norm());
    dt = std::max({dt, (morton.contacts.tangential_force[c] - user.contacts.tangential_force[c]).norm(),
                   (written.contacts.tangential_force[c] - user.contacts.tangential_force[c]).norm()});
    CHECK(morton.contacts.overlap[c] == rel(user.contacts.overlap[c], 1e-6));
  }
  REQUIRE(t_max > 0.0);
  CHECK(dt < 1e-8 * t_max);
  CHECK(s_morton.residual.max_force_residual == rel(s_user.residual.max_force_residual, 1e-6));
  CHECK(s_morton.residual.stress_error == rel(s_user.residual.stress_error, 1e-6));
  MESSAGE("Morton vs user order: ", s_morton.rebuilds, " rebuilds, |dx| ", dx / a, " a, |dT| ",
          dt / t_max, " max |T|");
}
