// Bond-orientational order: perfect lattices against their analytic Q4 and Q6, rotation
// invariance, an isotropic (ideal-gas) set of bonds, and the crystal-like rule.
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <random>

#include "analysis/bond_order.hpp"
#include "approx.hpp"
#include "lattice.hpp"
#include "model/errors.hpp"

using namespace granpack;
using granpack::test::rel;

namespace {

constexpr double kA = 1e-3;  // diameter a, m

// The 12 nearest neighbours of an FCC site (the cuboctahedron) at distance d around c,
// rotated by R, in a cubic cell of side 10 a: a cluster far from its periodic images.
Packing fcc_cluster(const Eigen::Matrix3d& R, double d) {
  Packing p;
  p.cell.length = Vec3::Constant(10.0 * kA);
  const Vec3 c = Vec3::Constant(5.0 * kA);
  std::vector<Vec3> shell;
  for (int s1 : {-1, 1})
    for (int s2 : {-1, 1}) {
      shell.emplace_back(s1, s2, 0);
      shell.emplace_back(s1, 0, s2);
      shell.emplace_back(0, s1, s2);
    }
  p.resize(13);
  p.position[0] = c;
  for (int k = 0; k < 12; ++k) p.position[k + 1] = c + R * (shell[k] * (d / std::sqrt(2.0)));
  for (double& r : p.radius) r = 0.5 * kA;
  return p;
}

// Hexagonal close packing: an orthorhombic cell of 4 grains (sides d, sqrt 3 d, sqrt(8/3) d),
// repeated 3 x 2 x 2 times; every grain touches 12 neighbours at distance d.
Packing hcp_lattice(double d) {
  const Vec3 side(d, std::sqrt(3.0) * d, std::sqrt(8.0 / 3.0) * d);
  const Vec3 basis[4] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 5.0 / 6.0, 0.5}, {0, 1.0 / 3.0, 0.5}};
  const int m[3] = {3, 2, 2};
  Packing p;
  p.resize(4 * m[0] * m[1] * m[2]);
  int k = 0;
  for (int x = 0; x < m[0]; ++x)
    for (int y = 0; y < m[1]; ++y)
      for (int z = 0; z < m[2]; ++z)
        for (const Vec3& b : basis) {
          p.position[k] = (Vec3(x, y, z) + b + Vec3::Constant(0.1)).cwiseProduct(side);
          p.radius[k++] = 0.5 * kA;
        }
  p.cell.length = Vec3(m[0] * side[0], m[1] * side[1], m[2] * side[2]);
  return p;
}

}  // namespace

TEST_CASE("bond order: hexagonal close packing gives its analytic Q4, Q6") {
  const Packing p = hcp_lattice(0.999 * kA);
  const BondOrder b = bond_order(p);
  CHECK(b.mean_neighbors == rel(12.0, 1e-15));
  CHECK(b.Q4 == rel(0.097222, 1e-4));
  CHECK(b.Q6 == rel(0.484762, 1e-5));
  for (int i = 0; i < p.size(); ++i) CHECK(b.q6[i] == rel(0.484762, 1e-5));
  MESSAGE("HCP: crystal-like ", b.crystal_fraction, ", connections of grain 0: ", b.connections[0]);
  CHECK(b.crystal_fraction == 1.0);  // the two sublattices' q6 match well enough (d6 > 0.7)
}

TEST_CASE("bond order: FCC and simple cubic lattices give their analytic Q4, Q6") {
  // Nearest-neighbour shell: FCC Q4 = 0.190941, Q6 =
  // 0.574524; simple cubic Q4 = 0.763763, Q6 = 0.353553 (Steinhardt et al. 1983).
  for (double spacing : {1.0, 0.99}) {  // touching, and compressed by 1 % (100 MPa, kappa ~ 84)
    const Packing p = test::fcc_lattice(3, kA, spacing * kA);
    const BondOrder b = bond_order(p);
    CHECK(b.bonds == 6 * p.size());
    CHECK(b.mean_neighbors == rel(12.0, 1e-15));
    CHECK(b.Q4 == rel(0.190941, 1e-5));
    CHECK(b.Q6 == rel(0.574524, 1e-5));
    CHECK(b.mean_q6 == rel(0.574524, 1e-5));
    for (int i = 0; i < p.size(); ++i) {
      CHECK(b.neighbors[i] == 12);
      CHECK(b.connections[i] == 12);  // identical neighbourhoods: d6 = 1 on every bond
    }
    CHECK(b.crystal_like == p.size());
    CHECK(b.crystal_fraction == 1.0);
  }
  const Packing sc = test::simple_cubic_lattice(4, kA, 0.999 * kA, 0.0);
  const BondOrder s = bond_order(sc);
  CHECK(s.mean_neighbors == rel(6.0, 1e-15));
  CHECK(s.Q4 == rel(0.763763, 1e-5));
  CHECK(s.Q6 == rel(0.353553, 1e-5));
  CHECK(s.q6[7] == rel(0.353553, 1e-5));
  // Six bonds, all connected: below the 7 of a crystal-like grain, unless asked for 6.
  CHECK(s.connections[7] == 6);
  CHECK(s.crystal_like == 0);
  BondOrderOptions six;
  six.min_connections = 6;
  CHECK(bond_order(sc, six).crystal_fraction == 1.0);
}

TEST_CASE("bond order: q_l and Q_l do not change under a rigid rotation") {
  const BondOrder b0 = bond_order(fcc_cluster(Eigen::Matrix3d::Identity(), 0.999 * kA));
  CHECK(b0.neighbors[0] == 12);
  CHECK(b0.q6[0] == rel(0.574524, 1e-5));
  CHECK(b0.q4[0] == rel(0.190941, 1e-5));
  CHECK(b0.neighbors[1] == 5);  // a cuboctahedron vertex: the centre and 4 shell neighbours
  for (const Eigen::Vector3d& axis : {Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(-0.3, 0.1, 1)}) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(0.7 + axis.x(), axis.normalized()).toRotationMatrix();
    const BondOrder b = bond_order(fcc_cluster(R, 0.999 * kA));
    CHECK(b.bonds == b0.bonds);
    CHECK(b.Q4 == rel(b0.Q4, 1e-12));
    CHECK(b.Q6 == rel(b0.Q6, 1e-12));
    for (int i = 0; i < 13; ++i) {
      CHECK(b.q4[i] == rel(b0.q4[i], 1e-12));
      CHECK(b.q6[i] == rel(b0.q6[i], 1e-12));
      CHECK(b.connections[i] == b0.connections[i]);
    }
  }
}

TEST_CASE("bond order: independent random centres have no orientational order") {
  // 4000 uniform centres at the number density of Phi = 0.6: ~10 bonds a grain, isotropic,
  // so Q6 ~ 1/sqrt(bonds) ~ 0.01 and no grain has 7 neighbourhood-matching bonds.
  Packing p;
  const int n = 4000;
  p.resize(n);
  const double L = std::cbrt(n * M_PI / 6.0 / 0.6) * kA;
  p.cell.length = Vec3::Constant(L);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, L);
  for (int i = 0; i < n; ++i) {
    p.position[i] = Vec3(u(rng), u(rng), u(rng));
    p.radius[i] = 0.5 * kA;
  }
  const BondOrder b = bond_order(p);
  CHECK(b.mean_neighbors ==
        doctest::Approx(0.6 * 6.0 / M_PI * 4.0 * M_PI / 3.0 * 1.3 * 1.3 * 1.3).epsilon(0.05));
  CHECK(b.Q6 < 0.03);
  CHECK(b.Q4 < 0.03);
  CHECK(b.crystal_fraction < 0.01);
}

TEST_CASE("bond order: invalid options and too small a cell are refused") {
  const Packing p = test::fcc_lattice(2, kA, kA);  // cell 2.83 a: half of it 1.41 a
  BondOrderOptions o;
  o.r_cut = 1.5;
  CHECK_THROWS_WITH_AS(bond_order(p, o),
                       doctest::Contains("--bond-rcut) 1.5 a must be < half the shortest cell "
                                         "length, 1.414 a: use a smaller cutoff"),
                       InputError);
  o.r_cut = 0.0;
  CHECK_THROWS_AS(bond_order(p, o), InputError);
  o = {};
  o.dot_threshold = 1.0;
  CHECK_THROWS_AS(bond_order(p, o), InputError);
  o = {};
  o.min_connections = 0;
  CHECK_THROWS_AS(bond_order(p, o), InputError);
  CHECK(bond_order(p).crystal_fraction == 1.0);  // 1.3 a fits
}
