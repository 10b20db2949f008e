// Tiling a periodic packing K x K x K (model/tiling): the copies are the same packing, so
// every intensive quantity of the state is unchanged and the contacts are K^3 times as many.
#include <doctest/doctest.h>

#include <string>

#include "analysis/state_report.hpp"
#include "approx.hpp"
#include "io/state_io.hpp"
#include "model/errors.hpp"
#include "model/tiling.hpp"

using namespace granpack;
using granpack::test::rel;

TEST_CASE("tiling keeps Phi, z, x0, the stress and the residuals of a frictional state") {
  const Packing one = read_state(std::string(GRANPACK_TEST_DATA) + "/D-n150-seed4-10kPa.gps");
  REQUIRE(one.contacts.size() > 0);
  const StateReport a = analyze_state(one, one.pressure);
  for (int k : {2, 3}) {
    CAPTURE(k);
    const Packing tiled = tile_packing(one, k);
    const int copies = k * k * k;
    REQUIRE(tiled.size() == copies * one.size());
    CHECK(tiled.contacts.size() == copies * one.contacts.size());
    const StateReport b = analyze_state(tiled, tiled.pressure);
    CHECK(b.phi == rel(a.phi, 1e-12));  // sums of K^3 n sphere volumes: round-off only
    CHECK(b.z == rel(a.z, 1e-12));
    CHECK(b.contacts == copies * a.contacts);
    CHECK(b.rattlers == copies * a.rattlers);
    // The tangential forces enter the diagonal stresses: a history carried to the wrong
    // pair or with the wrong sign would change them at the 1e-2 level (T/N ~ 0.1).
    for (int d = 0; d < 3; ++d) CHECK(b.stress(d, d) == rel(a.stress(d, d), 1e-9));
    // Positions x + c L are rounded anew: overlaps move by ~ulp(L), forces by ~ulp(L)/h.
    CHECK(b.equilibrium.max_force_residual == rel(a.equilibrium.max_force_residual, 1e-4));
    CHECK(b.equilibrium.max_moment_residual == rel(a.equilibrium.max_moment_residual, 1e-4));
  }
}

TEST_CASE("tiling refuses a copy count out of range") {
  const Packing one = read_state(std::string(GRANPACK_TEST_DATA) + "/D-n150-seed4-10kPa.gps");
  CHECK_THROWS_AS(tile_packing(one, 0), InputError);
  CHECK_THROWS_AS(tile_packing(one, 65), InputError);
  const Packing same = tile_packing(one, 1);
  CHECK(same.position == one.position);
  CHECK(same.contacts.tangential_force == one.contacts.tangential_force);
}
