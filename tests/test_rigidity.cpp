// Force indeterminacy and mechanisms of contact networks (solvers/network/rigidity.hpp):
// lattices whose self-stresses and floppy modes are counted by hand, Maxwell's count on a
// disordered packing, and the equilibrium forces of a packing as one of its self-stresses.
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <cmath>
#include <string>
#include <vector>

#include "contact/static_forces.hpp"
#include "io/state_io.hpp"
#include "lattice.hpp"
#include "model/errors.hpp"
#include "network/rigidity.hpp"

using namespace granpack;

namespace {

constexpr double kDiameter = 1e-3;

// Simple cubic lattice, m^3 grains at spacing 0.999 a: 3 m^3 contacts.
Packing simple_cubic(int m, double friction) {
  return test::simple_cubic_lattice(m, kDiameter, 0.999 * kDiameter, friction);
}

RigidityReport of(const Packing& p) { return rigidity(p, compute_static_forces(p)); }

// Rank of G by a dense SVD: singular values above 1e-8 of the largest (the spectra of these
// matrices have a gap of ~14 decades).
long svd_rank(const Packing& p, bool sliding_as_one) {
  const EquilibriumMatrix m = equilibrium_matrix(p, compute_static_forces(p), {}, sliding_as_one);
  const Eigen::MatrixXd G(m.G);
  const Eigen::VectorXd s = Eigen::BDCSVD<Eigen::MatrixXd>(G).singularValues();
  long r = 0;
  for (int k = 0; k < s.size(); ++k) r += s[k] > 1e-8 * s[0];
  return r;
}

}  // namespace

TEST_CASE("rigidity: frictionless FCC has 3n + 3 self-stresses and only the 3 translations") {
  Packing p = test::fcc_lattice(3, kDiameter, 0.999 * kDiameter);
  p.material.friction = 0.0;
  const int n = p.size();
  const RigidityReport r = of(p);
  CHECK(r.grains == n);
  CHECK(r.contacts == 6 * n);
  CHECK(r.unknowns == 6L * n);
  CHECK(r.dofs == 3L * n);
  CHECK(r.rank == 3L * n - 3);
  CHECK(r.mechanisms == 3);
  CHECK(r.force_indeterminacy == 3L * n + 3);
}

TEST_CASE("rigidity: frictionless simple cubic: a self-stress and a floppy mode per contact line") {
  // Periodic m^3 simple cubic: contacts along the three axes only. Each of the 3 m^2 lines
  // of contacts carries a uniform force along it (a self-stress). The motions that deform
  // no contact are u_x constant along every x-line (m^2 of them), u_y along every y-line
  // and u_z along every z-line: 3 m^2, the 3 translations among them. So rank = 3 n - 3 m^2
  // and h = N_c - rank = 3 m^2.
  const int m = 4;
  const Packing p = simple_cubic(m, 0.0);
  const RigidityReport r = of(p);
  CHECK(r.contacts == 3 * m * m * m);
  CHECK(r.mechanisms == 3L * m * m);
  CHECK(r.force_indeterminacy == 3L * m * m);
}

TEST_CASE("rigidity: frictional FCC: 12n + 3 self-stresses, rotations locked by the triangles") {
  Packing p = test::fcc_lattice(3, kDiameter, 0.999 * kDiameter);
  p.material.friction = 0.3;
  const int n = p.size();
  const RigidityReport r = of(p);
  CHECK(r.unknowns == 18L * n);
  CHECK(r.dofs == 6L * n);
  CHECK(r.mechanisms == 3);
  CHECK(r.force_indeterminacy == 12L * n + 3);
  CHECK(r.sliding == 0);  // no history: T = 0
  CHECK(r.force_indeterminacy_sliding == r.force_indeterminacy);
}

TEST_CASE("rigidity: frictional simple cubic has gear modes that frictionless counting misses") {
  // Grains rotating about z with alternating signs along x and y (a checkerboard of gears)
  // slide at no contact: (theta_i + theta_j) x n = 0 on every bond. The frictional count
  // finds more than the 3 translations.
  const Packing p = simple_cubic(4, 0.3);
  const RigidityReport r = of(p);
  CHECK(r.mechanisms > 3);
  CHECK(r.rank == svd_rank(p, false));
}

TEST_CASE("rigidity: a D packing: the rank of a dense SVD, one spin per two-contact grain") {
  const Packing p = read_state(std::string(GRANPACK_TEST_DATA) + "/D-n150-seed4-10kPa.gps");
  const ContactForces f = compute_static_forces(p);
  const RigidityReport r = rigidity(p, f);
  CHECK(r.grains > 0);
  CHECK(r.unknowns == 3L * r.contacts);
  CHECK(r.dofs == 6L * r.grains);
  // SuiteSparseQR's estimate against a dense SVD, with three and with one unknown per
  // sliding contact.
  CHECK(r.rank == svd_rank(p, false));
  CHECK(r.rank_sliding == svd_rank(p, true));
  CHECK(r.force_indeterminacy >= 1);  // its own forces balance every grain under no load
  // The mechanisms: the 3 translations and a spin of each backbone grain on two contacts
  // about the line through them (nothing else on this packing).
  const Backbone b = find_backbone(p, f);
  std::vector<int> degree(p.size(), 0);
  for (std::size_t c = 0; c < f.size(); ++c)
    if (b.contact_active[c]) ++degree[f.i[c]], ++degree[f.j[c]];
  long two = 0;
  for (int k = 0; k < p.size(); ++k) two += !b.is_rattler[k] && degree[k] == 2;
  CHECK(two > 0);
  CHECK(r.mechanisms == 3 + two);
  // Sliding contacts as one unknown: two fewer per sliding contact, the rank no larger.
  CHECK(r.sliding > 0);
  CHECK(r.unknowns_sliding == r.unknowns - 2L * r.sliding);
  CHECK(r.rank_sliding <= r.rank);
}

TEST_CASE("rigidity: bad options and an empty packing are refused") {
  Packing p = test::fcc_lattice(2, kDiameter, 0.999 * kDiameter);
  RigidityOptions o;
  o.sliding_tolerance = 1.0;
  CHECK_THROWS_WITH_AS(rigidity(p, compute_static_forces(p), o),
                       doctest::Contains("sliding_tolerance = 1"), InputError);
  Packing empty;
  CHECK_THROWS_WITH_AS(rigidity(empty, ContactForces{}), doctest::Contains("empty packing"),
                       InputError);
}
