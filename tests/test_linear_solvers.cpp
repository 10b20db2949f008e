// The linear algebra behind Newton's method (solvers/newton): GMRES and the bordered
// (grains + cell) solves, against dense LU on small systems.
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <cfloat>
#include <cmath>
#include <random>
#include <stdexcept>

#include "quasistatic/bordered_solver.hpp"
#include "approx.hpp"
#include "lattice.hpp"
#include "quasistatic/gmres.hpp"
#include "quasistatic/sparse_solver.hpp"

using namespace granpack;

namespace {

// A diagonally dominant unsymmetric sparse system with a 3-row dense border, the shape
// of network_model's stiffness: A tridiagonal-plus-random, B/C dense, D 3 x 3.
SparseMatrix bordered_matrix(int m, double asymmetry, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Triplet<double>> t;
  for (int q = 0; q < m; ++q) {
    t.emplace_back(q, q, 4.0 + u(rng) * 0.5);
    if (q + 1 < m) {
      const double s = u(rng);
      t.emplace_back(q, q + 1, s + asymmetry * u(rng));
      t.emplace_back(q + 1, q, s);
    }
    for (int c = 0; c < 3; ++c) {
      t.emplace_back(q, m + c, 0.3 * u(rng));
      t.emplace_back(m + c, q, 0.3 * u(rng));
    }
  }
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) t.emplace_back(m + r, m + c, (r == c ? 2.0 * m : 0.0) + u(rng));
  SparseMatrix K(m + 3, m + 3);
  K.setFromTriplets(t.begin(), t.end());
  return K;
}

}  // namespace

TEST_CASE("gmres: full restart cycles solve an unsymmetric system in at most n iterations") {
  // With restart >= n and no preconditioner, GMRES is exact after n iterations; a
  // Krylov cycle cut short after one iteration (a breakdown test reading a zeroed
  // Hessenberg entry) would stagnate instead.
  const int n = 30;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(n, n) * 3.0;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) M(r, c) += u(rng);
  Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(n, [&](Eigen::Index) { return u(rng); });
  Eigen::VectorXd x;
  auto apply = [&](const Eigen::VectorXd& v, Eigen::VectorXd& out) { out = M * v; };
  auto ident = [](const Eigen::VectorXd& v, Eigen::VectorXd& out) { out = v; };
  const GmresResult r = gmres(apply, ident, b, 1e-12, 40, 200, x);
  CHECK(r.converged);
  CHECK(r.iterations <= n);
  CHECK((M * x - b).norm() <= 1e-11 * b.norm());
  const Eigen::VectorXd exact = M.fullPivLu().solve(b);
  CHECK((x - exact).norm() <= 1e-9 * exact.norm());
}

TEST_CASE("bordered solver: GMRES with the symmetric-part preconditioner and the direct path agree") {
  const int m = 200;
  const SparseMatrix K = bordered_matrix(m, 0.4, 7);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd f = Eigen::VectorXd::NullaryExpr(m + 3, [&](Eigen::Index) { return u(rng); });
  Eigen::MatrixXd Kd(K);
  for (double lambda : {0.0, 0.5}) {
    CAPTURE(lambda);
    Eigen::MatrixXd Ks = Kd;
    for (int q = 0; q < m; ++q) Ks(q, q) += lambda;
    const Eigen::VectorXd exact = Ks.fullPivLu().solve(f);
    BorderedSolver krylov(LinearSolverKind::Auto, 1e-12);
    Eigen::VectorXd dq;
    REQUIRE(krylov.solve(K, f, lambda, false, dq));
    CHECK((dq - exact).norm() <= 1e-9 * exact.norm());
    if (have_suitesparse()) {
      CHECK(krylov.backend() == "gmres+cholmod");
      CHECK(krylov.krylov_iterations() > 0);
    }
    BorderedSolver lu(have_suitesparse() ? LinearSolverKind::Umfpack : LinearSolverKind::EigenLu);
    REQUIRE(lu.solve(K, f, lambda, false, dq));
    CHECK((dq - exact).norm() <= 1e-10 * exact.norm());
  }
}

TEST_CASE("bordered solver: the next unsymmetric solve reuses the factor, and still meets its tolerance") {
  if (!have_suitesparse()) return;
  const int m = 200;
  const SparseMatrix K = bordered_matrix(m, 0.4, 7);
  const Eigen::VectorXd f = Eigen::VectorXd::LinSpaced(m + 3, -1.0, 2.0);
  BorderedSolver s(LinearSolverKind::Auto, 1e-11);
  Eigen::VectorXd dq;
  REQUIRE(s.solve(K, f, 0.0, false, dq));
  CHECK(s.factorizations() == 1);
  CHECK(s.reused_preconditioners() == 0);
  // A nearby matrix (the next Newton iterate): the old factor preconditions it.
  SparseMatrix K2 = K;
  for (int q = 0; q < m; ++q) K2.coeffRef(q, q) *= 1.0 + 1e-3 * std::sin(q);
  K2.coeffRef(m, 0) += 0.01;  // and the cell border changes too
  REQUIRE(s.solve(K2, f, 0.0, false, dq));
  CHECK(s.factorizations() == 1);
  CHECK(s.reused_preconditioners() == 1);
  const Eigen::VectorXd exact2 = Eigen::MatrixXd(K2).fullPivLu().solve(f);
  CHECK((dq - exact2).norm() <= 1e-9 * exact2.norm());
  // A matrix the old factor cannot precondition within one restart cycle: refactorised.
  SparseMatrix K3 = K;
  for (int q = 0; q < m; ++q) K3.coeffRef(q, q) *= std::pow(10.0, 3.0 * std::sin(1.7 * q));
  REQUIRE(s.solve(K3, f, 0.0, false, dq));
  CHECK(s.factorizations() >= 2);
  const Eigen::VectorXd exact3 = Eigen::MatrixXd(K3).fullPivLu().solve(f);
  CHECK((dq - exact3).norm() <= 1e-9 * exact3.norm());
}

TEST_CASE("bordered solver: a reused factor that costs many iterations is refreshed at the next solve") {
  if (!have_suitesparse()) return;
  const int m = 200;
  const SparseMatrix K = bordered_matrix(m, 0.4, 7);
  SparseMatrix K2 = K;  // far enough that the old factor needs several iterations
  for (int q = 0; q < m; ++q) K2.coeffRef(q, q) *= 1.0 + 0.3 * std::sin(q);
  const Eigen::VectorXd f = Eigen::VectorXd::LinSpaced(m + 3, -1.0, 2.0);
  BorderedSolver s(LinearSolverKind::Auto, 1e-11);
  Eigen::VectorXd dq;
  int refresh = 0;
  long factorizations = 0;
  SUBCASE("refresh after more than 3 iterations") {
    refresh = 3;
    factorizations = 2;
  }
  SUBCASE("never") { factorizations = 1; }
  s.set_refresh_iterations(refresh);
  REQUIRE(s.solve(K, f, 0.0, false, dq));
  const long k0 = s.krylov_iterations();
  REQUIRE(s.solve(K2, f, 0.0, false, dq));  // reused: converges, in more than 3 iterations
  CHECK(s.reused_preconditioners() == 1);
  CHECK(s.krylov_iterations() - k0 > 3);
  CHECK(s.factorizations() == 1);
  REQUIRE(s.solve(K2, f, 0.0, false, dq));  // refreshed, or reused again
  CHECK(s.factorizations() == factorizations);
  CHECK(s.reused_preconditioners() == 3 - factorizations);
  const Eigen::VectorXd exact = Eigen::MatrixXd(K2).fullPivLu().solve(f);
  CHECK((dq - exact).norm() <= 1e-9 * exact.norm());
}

TEST_CASE("bordered solver: a symmetric system by Cholesky and the Schur complement on the cell") {
  const int m = 150;
  SparseMatrix K = bordered_matrix(m, 0.0, 5);
  K = 0.5 * (K + SparseMatrix(K.transpose()));
  Eigen::VectorXd f = Eigen::VectorXd::LinSpaced(m + 3, -1.0, 2.0);
  const Eigen::VectorXd exact = Eigen::MatrixXd(K).fullPivLu().solve(f);
  BorderedSolver chol(LinearSolverKind::Auto);
  Eigen::VectorXd dq;
  REQUIRE(chol.solve(K, f, 0.0, true, dq));
  CHECK((dq - exact).norm() <= 1e-10 * exact.norm());
  CHECK(chol.krylov_iterations() == 0);
  // An indefinite A is refused by the Cholesky factorisation (the caller shifts it).
  SparseMatrix bad = K;
  bad.coeffRef(3, 3) = -50.0;
  CHECK_FALSE(chol.solve(bad, f, 0.0, true, dq));
  // ...and the same solver, its symbolic analysis reused after the failed numeric
  // factorisation, solves the good matrix again.
  REQUIRE(chol.solve(K, f, 0.0, true, dq));
  CHECK((dq - exact).norm() <= 1e-10 * exact.norm());
}

TEST_CASE("network model: the round-off floor of an FCC lattice follows N (3/2 ulp(h)/h + 2 eps) per contact") {
  // Every contact of the lattice carries the same N and h, and each grain has 12, so the
  // floor is sqrt(12) N (3/2 ulp(h)/h + 2 eps) / (P a^2) exactly: the overlap is formed
  // without cancellation (Packing::overlap), so it no longer carries ulp(L) (which made
  // the floor 1e-10 at 10 kPa, n = 4000).
  const double a = 1e-3;
  const double spacing[2] = {0.999e-3, 0.9999e-3};
  for (int s = 0; s < 2; ++s) {
    Packing p = test::fcc_lattice(2, a, spacing[s]);
    p.material.friction = 0.0;  // mu > 0 adds the tangential term (below)
    NetworkModel m(p, 1e4, 0.1);
    m.evaluate(p, false);
    const double h = a - spacing[s];
    const double N = m.elastic_energy() / (0.4 * h * m.touching());  // W = sum (2/5) N h
    const double h_ulp = std::nextafter(h, INFINITY) - h;
    REQUIRE(m.touching() == 6 * p.size());
    const double expect =
        std::sqrt(12.0) * N * (1.5 * h_ulp / h + 2.0 * DBL_EPSILON) / (1e4 * a * a);
    CHECK(m.round_off_floor() == test::rel(expect, 1e-3));
    // mu > 0: + K_T eps (R_i + R_j) per contact, K_T = alpha_T K_N, K_N = (3/2) N / h.
    Packing pf = p;
    pf.material.friction = 0.3;
    NetworkModel mf(pf, 1e4, 0.1);
    mf.evaluate(pf, false);
    const double dT = pf.material.tangential_ratio() * 1.5 * N / h * DBL_EPSILON * a;
    CHECK(mf.round_off_floor() == test::rel(expect + std::sqrt(12.0) * dT / (1e4 * a * a), 1e-3));
    // The old floor of absolute double positions, (3/2) N ulp(L) / h, is 1e3x higher.
    const double L = p.cell.length.maxCoeff();
    CHECK(m.round_off_floor() < 1e-2 * std::sqrt(12.0) * 1.5 * N *
                                    (std::nextafter(L, INFINITY) - L) / h / (1e4 * a * a));
  }
}

TEST_CASE("sparse solver: the single-precision factorisation solves to float accuracy") {
  if (!have_suitesparse()) return;
  // 3 unknowns per node of a 14^3 grid, 7-point coupling with random 3x3 blocks made SPD
  // by diagonal dominance: supernodes of every width (the kernels' four-column groups and
  // their remainders), rows below them, and a fill-reducing permutation.
  const int g = 14, nn = g * g * g, n = 3 * nn;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Triplet<double>> t;
  std::vector<double> rowsum(n, 0.0);
  auto node = [&](int i, int j, int k) { return (i * g + j) * g + k; };
  for (int i = 0; i < g; ++i)
    for (int j = 0; j < g; ++j)
      for (int k = 0; k < g; ++k) {
        const int a = node(i, j, k);
        const int nb[3] = {i + 1 < g ? node(i + 1, j, k) : -1, j + 1 < g ? node(i, j + 1, k) : -1,
                           k + 1 < g ? node(i, j, k + 1) : -1};
        for (int b : nb) {
          if (b < 0) continue;
          for (int p = 0; p < 3; ++p)
            for (int q = 0; q < 3; ++q) {
              const double v = u(rng);
              t.emplace_back(3 * a + p, 3 * b + q, v);
              t.emplace_back(3 * b + q, 3 * a + p, v);
              rowsum[3 * a + p] += std::abs(v);
              rowsum[3 * b + q] += std::abs(v);
            }
        }
      }
  for (int q = 0; q < n; ++q) t.emplace_back(q, q, rowsum[q] + 1e-3);
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  const Eigen::VectorXd b = Eigen::VectorXd::Random(n);
  SparseSolver twice(LinearSolverKind::Cholmod), once(LinearSolverKind::Cholmod);
  once.set_single_precision_solves(true);
  REQUIRE(twice.factorize(A, true));
  REQUIRE(once.factorize(A, true));
  Eigen::VectorXd xd, xs;
  REQUIRE(twice.solve(b, xd));
  REQUIRE(once.solve(b, xs));
  const double diff = (xs - xd).norm() / xd.norm();
  CHECK(diff < 1e-5);    // L rounded to float: ~1e-7 relative, times the conditioning
  CHECK(diff > 1e-12);   // and it is the single-precision path
  CHECK((A * xs - b).norm() / b.norm() < 1e-5);
  CHECK((A * xd - b).norm() / b.norm() < 1e-12);
  // A new factorisation replaces the copy.
  Eigen::SparseMatrix<double> A2 = A;
  for (int q = 0; q < n; ++q) A2.coeffRef(q, q) *= 2.0;
  REQUIRE(once.factorize(A2, true));
  REQUIRE(once.solve(b, xs));
  CHECK((A2 * xs - b).norm() / b.norm() < 1e-5);
  // A factorisation that fails leaves nothing to solve with.
  Eigen::SparseMatrix<double> A3 = A;
  A3.coeffRef(n / 2, n / 2) = -1.0;
  CHECK_FALSE(once.factorize(A3, true));
  CHECK_FALSE(once.solve(b, xs));
  REQUIRE(once.factorize(A, true));
  REQUIRE(once.solve(b, xs));
  CHECK((A * xs - b).norm() / b.norm() < 1e-5);
  // Switched to double, a new factorisation leaves no float factor behind.
  once.set_single_precision_solves(false);
  REQUIRE(once.factorize(A2, true));
  REQUIRE(once.solve(b, xs));
  CHECK((A2 * xs - b).norm() / b.norm() < 1e-12);
  // The float path reads both triangles: one triangle alone is refused, not misread.
  const Eigen::SparseMatrix<double> lower = A.triangularView<Eigen::Lower>();
  SparseSolver flt(LinearSolverKind::Cholmod);
  flt.set_single_precision_solves(true);
  CHECK_THROWS_AS(flt.factorize(lower, true), std::invalid_argument);
}

TEST_CASE("sparse solver: a matrix positive definite only in double has no float factor") {
  if (!have_suitesparse()) return;
  // [[1, 1], [1, 1 + 1e-10]]: determinant 1e-10 > 0, but 1 + 1e-10 is 1 in floats, whose
  // Cholesky factorisation then meets a zero pivot (single_precision_factor.hpp: the caller
  // must shift such a matrix).
  Eigen::SparseMatrix<double> A(2, 2);
  A.insert(0, 0) = 1.0;
  A.insert(1, 0) = 1.0;
  A.insert(0, 1) = 1.0;
  A.insert(1, 1) = 1.0 + 1e-10;
  A.makeCompressed();
  SparseSolver dbl(LinearSolverKind::Cholmod), flt(LinearSolverKind::Cholmod);
  flt.set_single_precision_solves(true);
  CHECK(dbl.factorize(A, true));
  CHECK_FALSE(flt.factorize(A, true));
  A.coeffRef(1, 1) = 1.5;
  REQUIRE(flt.factorize(A, true));
  Eigen::VectorXd x;
  REQUIRE(flt.solve(Eigen::Vector2d(1.0, 2.0), x));
  CHECK(x[0] == doctest::Approx(-1.0).epsilon(1e-6));  // [[1, 1], [1, 1.5]] x = (1, 2)
  CHECK(x[1] == doctest::Approx(2.0).epsilon(1e-6));
}
