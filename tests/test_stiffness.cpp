// The Newton stiffness K~ = -df~/dq~ (solvers/quasistatic/network_model.hpp) against central
// finite differences of the generalised forces, block by block (STYLE.md 9).
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <random>

#include "approx.hpp"
#include "lattice.hpp"
#include "quasistatic/backbone_stiffness.hpp"
#include "quasistatic/network_model.hpp"
#include "quasistatic/stiffness_checker.hpp"

using namespace granpack;

namespace {

constexpr double kDiameter = 1e-3;
constexpr double kPressure = 1e6;

// A compressed FCC lattice, positions jittered so that no contact is degenerate.
Packing jittered_lattice(double friction, unsigned seed) {
  Packing p = test::fcc_lattice(2, kDiameter, 0.998 * kDiameter);
  p.material.friction = friction;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto& x : p.position) x += 2e-5 * kDiameter * Vec3(u(rng), u(rng), u(rng));
  return p;
}

Eigen::VectorXd random_step(int n, double size, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd v(n);
  for (int q = 0; q < n; ++q) v[q] = size * u(rng);
  return v;
}

// Every column of -df~/dq~ by central differences with the step `step` (m), then the
// stiffness at the reference (StiffnessChecker, solvers/quasistatic/stiffness_checker.hpp).
Eigen::MatrixXd fd_stiffness(NetworkModel& m, Packing& p, double step) {
  const Eigen::MatrixXd K = StiffnessChecker(step / m.mean_overlap()).finite_difference_matrix(m, p);
  m.evaluate(p, true);
  return K;
}

struct Blocks {
  std::vector<int> y, theta, e;
};
Blocks dof_blocks(const NetworkModel& m, int n) {
  Blocks b;
  for (int k = 0; k < n; ++k) {
    for (int q = 0; q < 3; ++q) {
      if (m.translation_dof(k) >= 0) b.y.push_back(m.translation_dof(k) + q);
      if (m.rotation_dof(k) >= 0) b.theta.push_back(m.rotation_dof(k) + q);
    }
  }
  for (int q = 0; q < 3; ++q) b.e.push_back(m.cell_dof() + q);
  return b;
}

// max |A - B| over rows x cols, relative to max |B| over the same block (0 if B = 0).
double block_error(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const std::vector<int>& rows,
                   const std::vector<int>& cols, double* scale = nullptr) {
  double err = 0.0, ref = 0.0;
  for (int r : rows)
    for (int c : cols) {
      err = std::max(err, std::abs(A(r, c) - B(r, c)));
      ref = std::max(ref, std::abs(B(r, c)));
    }
  if (scale) *scale = ref;

  return ref > 0.0 ? err / ref : err;
}

double overlap_of(const Packing& p) { return 0.002 * kDiameter; }

}  // namespace

TEST_CASE("stiffness: frictionless normal, geometric and cell blocks match finite differences") {
  Packing p = jittered_lattice(0.0, 1);
  NetworkModel m(p, kPressure, 0.1);
  m.begin_increment(p);
  m.evaluate(p, true);
  REQUIRE(m.touching() == 6 * p.size());
  const Eigen::MatrixXd K = Eigen::MatrixXd(m.stiffness());
  const Eigen::MatrixXd Kfd = fd_stiffness(m, p, 1e-4 * overlap_of(p));
  const Blocks b = dof_blocks(m, p.size());
  CHECK(b.theta.empty());  // mu = 0: no rotations
  double s = 0.0;
  CHECK(block_error(K, Kfd, b.y, b.y) < 1e-5);  // K_N n n - (N/d) P_n
  CHECK(block_error(K, Kfd, b.y, b.e) < 1e-5);  // cell coupling
  CHECK(block_error(K, Kfd, b.e, b.y) < 1e-5);
  CHECK(block_error(K, Kfd, b.e, b.e, &s) < 1e-5);
  CHECK(s > 0.0);
  // mu = 0: the stiffness is the enthalpy Hessian, symmetric.
  CHECK((K - K.transpose()).cwiseAbs().maxCoeff() < 1e-9 * K.cwiseAbs().maxCoeff());
}

TEST_CASE("stiffness: the geometric term -N/d (I - n n) is resolved by the finite differences") {
  Packing p = jittered_lattice(0.0, 2);
  NetworkModel m(p, kPressure, 0.1);
  m.begin_increment(p);
  m.evaluate(p, true);
  const Eigen::MatrixXd K = Eigen::MatrixXd(m.stiffness());
  const Eigen::MatrixXd Kfd = fd_stiffness(m, p, 1e-4 * overlap_of(p));
  // Rebuild the normal-only part sum K_N n n^T for grain 1's diagonal block and compare the
  // geometric remainder with finite differences.
  const ContactForces cf = m.contact_forces();
  const int g = 1;
  Mat3 kn = Mat3::Zero(), geo = Mat3::Zero();
  for (std::size_t c = 0; c < cf.size(); ++c) {
    if (cf.i[c] != g && cf.j[c] != g) continue;
    const Vec3& n = cf.normal[c];
    const double h = cf.overlap[c];
    const double d = kDiameter - h;
    const double KN = p.material.effective_modulus() * std::sqrt(0.25 * kDiameter * h);
    kn += KN * n * n.transpose();
    geo -= cf.normal_force[c] / d * (Mat3::Identity() - n * n.transpose());
  }
  const int r = m.translation_dof(g);
  REQUIRE(r >= 0);
  const Mat3 Kg = K.block<3, 3>(r, r), Kgfd = Kfd.block<3, 3>(r, r);
  CHECK((Kg - kn - geo).cwiseAbs().maxCoeff() < 1e-9 * kn.cwiseAbs().maxCoeff());
  CHECK((Kgfd - kn - geo).cwiseAbs().maxCoeff() < 0.05 * geo.cwiseAbs().maxCoeff());
}

namespace {

// Moves `grain` by `shift` mean overlaps along the nearest-neighbour direction (1,1,0)/sqrt2
// (1.5: the contact opposite opens; back: it closes again), then returns the exact
// stiffness at the new configuration (evaluated twice: the first may take the secant of
// the contacts whose overlap halved), after checking it against finite differences.
Eigen::MatrixXd move_and_check(NetworkModel& m, Packing& p, int grain, double shift, double fd_step) {
  p.position[grain] += shift * overlap_of(p) * Vec3(1.0, 1.0, 0.0).normalized();
  m.evaluate(p, false);
  m.update_statuses();
  m.evaluate(p, true);
  m.evaluate(p, true);
  const Eigen::MatrixXd K = Eigen::MatrixXd(m.stiffness());
  const Eigen::MatrixXd Kfd = fd_stiffness(m, p, fd_step * overlap_of(p));
  std::vector<int> dofs(m.dofs());
  for (int q = 0; q < m.dofs(); ++q) dofs[q] = q;
  CHECK(block_error(K, Kfd, dofs, dofs) < 1e-5);
  return K;
}

}  // namespace

TEST_CASE("stiffness: the in-place assembly follows a contact that opens and closes again") {
  // K~ is written into a fixed pattern (stiffness_pattern.hpp) rebuilt when the contact
  // set changes: after each change it must equal the finite differences and a fresh
  // model's assembly at the same configuration.
  Packing p = jittered_lattice(0.0, 5);
  NetworkModel m(p, kPressure, 0.1);
  m.begin_increment(p);
  m.evaluate(p, true);
  const int all = m.touching();
  REQUIRE(all == 6 * p.size());
  for (double shift : {1.5, -1.5}) {
    CAPTURE(shift);
    const Eigen::MatrixXd K = move_and_check(m, p, 0, shift, 1e-4);
    CHECK(m.touching() == (shift < 0.0 ? all : all - 1));
    NetworkModel fresh(p, kPressure, 0.1);
    fresh.begin_increment(p);
    fresh.evaluate(p, true);
    const Eigen::MatrixXd Kfresh = Eigen::MatrixXd(fresh.stiffness());
    REQUIRE(Kfresh.rows() == K.rows());
    CHECK((K - Kfresh).cwiseAbs().maxCoeff() <= 1e-12 * Kfresh.cwiseAbs().maxCoeff());
  }
}

TEST_CASE("stiffness: the in-place assembly with friction (6 unknowns per grain, rotation-only pinned grain)") {
  // mu > 0: grains have 6 unknowns and the pinned grain 3 (its rotations). A fresh model
  // would start another increment (other tangential history), so the reference is the
  // finite differences, after a contact opens and after it closes again (the move also
  // sets some ten contacts sliding: their blocks are checked with the rest).
  Packing p = jittered_lattice(0.3, 7);
  NetworkModel m(p, kPressure, 0.1);
  m.begin_increment(p);
  m.evaluate(p, false);
  m.apply_step(p, random_step(m.dofs(), 2e-3 * overlap_of(p), 11), 1.0);  // tangential loads
  m.evaluate(p, true);
  REQUIRE(m.rotation_dof(0) >= 0);
  CHECK(m.translation_dof(0) < 0);  // the pinned grain
  const int all = m.touching();
  for (double shift : {1.5, -1.5}) {
    CAPTURE(shift);
    move_and_check(m, p, 1, shift, 1e-5);
    CHECK(m.touching() == (shift < 0.0 ? all : all - 1));
  }
}

TEST_CASE("stiffness: the preconditioner matrix follows a pattern change that keeps the entry count") {
  // One contact closes while another opens (grain 1 back, grain 2 away): a new pattern with
  // as many stored entries as the last. The Completed matrix must take K~'s new structure:
  // its change K~_pre - K~ = sum (mu/2)^2 K_N g_t g_t^T stays symmetric positive semidefinite
  // (values written into a stale structure would land in the wrong places).
  Packing p = jittered_lattice(0.3, 7);
  NetworkModel m(p, kPressure, 0.1);
  m.set_preconditioner_matrix(PreconditionerMatrix::Completed);
  m.begin_increment(p);
  m.evaluate(p, false);
  m.apply_step(p, random_step(m.dofs(), 2e-3 * overlap_of(p), 11), 1.0);  // tangential loads
  const Vec3 dir = 1.5 * overlap_of(p) * Vec3(1.0, 1.0, 0.0).normalized();
  p.position[2] += dir;
  m.evaluate(p, false);
  m.update_statuses();
  m.evaluate(p, true);
  const Eigen::Index entries = m.stiffness().nonZeros();
  p.position[2] -= dir;
  p.position[3] += dir;
  m.evaluate(p, false);
  m.update_statuses();
  m.evaluate(p, true);
  REQUIRE(m.sliding() > 0);
  REQUIRE(m.stiffness().nonZeros() == entries);
  const SparseMatrix& K = m.stiffness();
  const SparseMatrix& P = m.preconditioner_stiffness();
  CHECK(std::equal(K.innerIndexPtr(), K.innerIndexPtr() + K.nonZeros(), P.innerIndexPtr()));
  const Eigen::MatrixXd change = Eigen::MatrixXd(P - K);
  const double big = change.cwiseAbs().maxCoeff();
  CHECK(big > 0.0);
  CHECK((change - change.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * big);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (change + change.transpose()));
  CHECK(eig.eigenvalues().minCoeff() >= -1e-12 * big);
}

TEST_CASE("stiffness: a contact whose overlap halved since the last stiffness gets the secant 2/3 K") {
  // An opening contact (network_model.cpp): Newton's tangent step on N ~ h^(3/2) goes to
  // h/3; the Jacobian of such a contact is scaled by 2/3 (secant N/h), for one evaluation.
  // Also a contact that closed during the increment (no overlap at its start, h0 = 0):
  // before 2026-12-20 it kept the tangent, and a grain whose new contacts were opening
  // again crept out of contact at h/3 per iteration (A, n = 4000, 100 -> 316 kPa: 12
  // iterations instead of 8).
  for (const bool closed_during : {false, true}) {
    CAPTURE(closed_during);
    Packing p = jittered_lattice(0.0, 6);
    NetworkModel m(p, kPressure, 0.1);
    const Vec3 dir = Vec3(1.0, 1.0, 0.0).normalized();
    const double h_mean = overlap_of(p);
    if (closed_during) p.position[1] += 2.0 * h_mean * dir;  // open at the increment start
    m.begin_increment(p);
    m.evaluate(p, true);
    if (closed_during) {
      p.position[1] -= 2.0 * h_mean * dir;  // closed again: h ~ h0 of the other case, h0 = 0
      m.evaluate(p, true);
    }
    p.position[1] += 0.7 * h_mean * dir;  // the contact opposite dir: h -> ~0.3 of its last value
    m.evaluate(p, true);
    const Eigen::MatrixXd K1 = Eigen::MatrixXd(m.stiffness());
    m.evaluate(p, true);
    const Eigen::MatrixXd K2 = Eigen::MatrixXd(m.stiffness());
    // The one contact of grain 1 with h < h0 / 2: its normal and geometric block.
    const ContactForces cf = m.contact_forces();
    Mat3 block = Mat3::Zero();
    int opening = 0;
    for (std::size_t c = 0; c < cf.size(); ++c) {
      if (cf.i[c] != 1 && cf.j[c] != 1) continue;
      if (cf.overlap[c] > 0.5 * overlap_of(p)) continue;
      ++opening;
      const Vec3& n = cf.normal[c];
      const double h = cf.overlap[c];
      const double KN = 1.5 * cf.normal_force[c] / h;  // Hertz: dN/dh = (3/2) N / h
      const Mat3 nn = n * n.transpose();
      block += KN * nn - cf.normal_force[c] / (kDiameter - h) * (Mat3::Identity() - nn);
    }
    REQUIRE(opening == 1);
    const int r = m.translation_dof(1);  // (grain 0 is pinned)
    REQUIRE(r >= 0);
    const Mat3 diff = K2.block<3, 3>(r, r) - K1.block<3, 3>(r, r);
    CHECK((diff - block / 3.0).cwiseAbs().maxCoeff() < 1e-6 * block.cwiseAbs().maxCoeff());
    // A grain that does not touch grain 1: its block is unchanged.
    std::vector<char> near(p.size(), 0);
    for (std::size_t c = 0; c < cf.size(); ++c)
      if (cf.i[c] == 1 || cf.j[c] == 1) near[cf.i[c]] = near[cf.j[c]] = 1;
    int far = -1;
    for (int k = 2; k < p.size() && far < 0; ++k)
      if (!near[k]) far = m.translation_dof(k);
    REQUIRE(far >= 0);
    CHECK((K2.block<3, 3>(far, far) - K1.block<3, 3>(far, far)).cwiseAbs().maxCoeff() == 0.0);
  }
}

TEST_CASE("stiffness: tangential stick blocks with history, twist and rotations match finite differences") {
  // K_T scaling s = min(1, sqrt(h/h0)) has a kink at h = h0 (as in the DEM law): the
  // second increment adds an affine compression (s = 1) or expansion (s < 1) large
  // against the finite-difference step, so that no contact sits on the kink.
  for (double sign : {1.0, -1.0}) {
    CAPTURE(sign);
    Packing p = jittered_lattice(0.3, 3);
    NetworkModel m(p, kPressure, 0.1);
    // First increment: a random displacement and rotation builds tangential forces.
    m.begin_increment(p);
    m.evaluate(p, false);
    m.apply_step(p, random_step(m.dofs(), 2e-3 * overlap_of(p), 7), 1.0);
    m.evaluate(p, false);
    m.commit(p);
    // Second increment, moved again: T0 != 0, r0 != r, Theta != 0.
    m.begin_increment(p);
    m.evaluate(p, false);
    m.apply_step(p, random_step(m.dofs(), 1e-3 * overlap_of(p), 8), 1.0);
    m.apply_affine(p, Vec3::Constant(-sign * 0.02 * overlap_of(p) / kDiameter));
    m.evaluate(p, false);
    m.update_statuses();  // expansion: the K_T scaling branch (unloading) for every contact
    m.evaluate(p, true);
    const Eigen::MatrixXd K = Eigen::MatrixXd(m.stiffness());
    const Eigen::MatrixXd Kfd = fd_stiffness(m, p, 1e-5 * overlap_of(p));
    const Blocks b = dof_blocks(m, p.size());
    CHECK(b.theta.size() == 3u * p.size());
    CHECK(block_error(K, Kfd, b.y, b.y) < 1e-5);
    CHECK(block_error(K, Kfd, b.y, b.theta) < 1e-5);
    CHECK(block_error(K, Kfd, b.theta, b.y) < 1e-5);
    CHECK(block_error(K, Kfd, b.theta, b.theta) < 1e-5);
    CHECK(block_error(K, Kfd, b.y, b.e) < 1e-5);
    CHECK(block_error(K, Kfd, b.e, b.y) < 1e-5);
    CHECK(block_error(K, Kfd, b.theta, b.e) < 1e-5);
    CHECK(block_error(K, Kfd, b.e, b.e) < 1e-5);
    CHECK(block_error(K, Kfd, b.e, b.theta) < 1e-5);
  }
}

TEST_CASE("stiffness: sliding contacts (consistent tangent on the cone) match finite differences") {
  Packing p = jittered_lattice(0.02, 4);
  NetworkModel m(p, kPressure, 0.1);
  m.begin_increment(p);
  m.evaluate(p, false);
  m.apply_step(p, random_step(m.dofs(), 0.05 * overlap_of(p), 9), 1.0);
  m.evaluate(p, false);
  CHECK(m.update_statuses() > 0);
  m.evaluate(p, true);
  REQUIRE(m.sliding() > 0);
  const Eigen::MatrixXd K = Eigen::MatrixXd(m.stiffness());
  const Eigen::MatrixXd Kfd = fd_stiffness(m, p, 1e-5 * overlap_of(p));
  const Blocks b = dof_blocks(m, p.size());
  std::vector<int> all(m.dofs());
  for (int q = 0; q < m.dofs(); ++q) all[q] = q;
  CHECK(block_error(K, Kfd, all, all) < 1e-5);
  CHECK(block_error(K, Kfd, b.theta, b.y) < 1e-5);
  // Sliding makes the stiffness unsymmetric.
  CHECK((K - K.transpose()).cwiseAbs().maxCoeff() > 1e-6 * K.cwiseAbs().maxCoeff());
}

namespace {

// K~_pre - K~ assembled from the contact list, on the grains' unknowns (y, theta; scales 1
// and 1/a): a sliding contact with normal n, T = mu N t^, K_N = (3/2) N / h, arms
// a_k = R_k - h/2 has the generalised vectors of its normal and t^ displacements
//   g_n = [y_i: -n, y_j: n],  g_t = [y_i: -t^, y_j: t^, theta_k: -(a_k / a) n x t^],
// and dN = -K_N g_n . dq~ enters T as mu dN t^ (forces and moments: g_t). So
//   SlipFree:  K~ - K~_pre = mu K_N g_t g_n^T   (rotation columns untouched),
//   Completed: K~_pre - K~ = (mu/2)^2 K_N g_t g_t^T,
// each times the contact's Jacobian scale (`secant(c)`: 2/3 for an opening contact).
template <class Secant>
Eigen::MatrixXd expected_change(const NetworkModel& m, const Packing& p, PreconditionerMatrix kind,
                                int& sliding, Secant secant) {
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(m.dofs(), m.dofs());
  const ContactForces cf = m.contact_forces();
  const double mu = p.material.friction;
  sliding = 0;
  for (std::size_t c = 0; c < cf.i.size(); ++c) {
    const Vec3& t = cf.tangential[c];
    if (t.norm() < (1.0 - 1e-9) * mu * cf.normal_force[c]) continue;
    ++sliding;
    const Vec3 n = cf.normal[c], that = t.normalized();
    const double kn = 1.5 * cf.normal_force[c] / cf.overlap[c] * secant(c);
    Eigen::VectorXd gn = Eigen::VectorXd::Zero(m.dofs()), gt = gn;
    const int g[2] = {cf.i[c], cf.j[c]};
    for (int s = 0; s < 2; ++s) {
      const double side = s == 1 ? 1.0 : -1.0;
      const int y = m.translation_dof(g[s]), th = m.rotation_dof(g[s]);
      if (y >= 0) gn.segment<3>(y) += side * n;
      if (y >= 0) gt.segment<3>(y) += side * that;
      const double arm = p.radius[g[s]] - 0.5 * cf.overlap[c];
      if (th >= 0) gt.segment<3>(th) -= (arm / kDiameter) * n.cross(that);
    }
    if (kind == PreconditionerMatrix::SlipFree)
      expected -= mu * kn * gt * gn.transpose();
    else
      expected += 0.25 * mu * mu * kn * gt * gt.transpose();
  }
  return expected;
}

// The network model of `p` with preconditioner matrix `kind`, history frozen at `p`.
NetworkModel preconditioned_model(const Packing& p, PreconditionerMatrix kind) {
  NetworkModel m(p, kPressure, 0.1);
  m.set_preconditioner_matrix(kind);
  m.begin_increment(p);
  return m;
}

std::vector<int> grain_dofs(const NetworkModel& m, int n) {
  const Blocks b = dof_blocks(m, n);
  std::vector<int> grains = b.y;
  grains.insert(grains.end(), b.theta.begin(), b.theta.end());
  return grains;
}

}  // namespace

TEST_CASE("stiffness: the preconditioner matrices change exactly the sliding contacts' blocks") {
  for (PreconditionerMatrix kind : {PreconditionerMatrix::SlipFree, PreconditionerMatrix::Completed}) {
    Packing p = jittered_lattice(0.02, 4);
    NetworkModel m = preconditioned_model(p, kind);
    m.evaluate(p, true);
    // Before anything slides the two matrices are the same.
    CHECK(Eigen::MatrixXd(m.stiffness() - m.preconditioner_stiffness()).cwiseAbs().maxCoeff() == 0.0);
    m.apply_step(p, random_step(m.dofs(), 0.05 * overlap_of(p), 9), 1.0);
    m.evaluate(p, false);
    CHECK(m.update_statuses() > 0);
    m.evaluate(p, true);
    REQUIRE(m.sliding() > 0);
    const Eigen::MatrixXd change = Eigen::MatrixXd(m.preconditioner_stiffness() - m.stiffness());
    int sliding = 0;
    const Eigen::MatrixXd expected = expected_change(m, p, kind, sliding, [](std::size_t) { return 1.0; });
    CHECK(sliding == m.sliding());
    const std::vector<int> grains = grain_dofs(m, p.size());
    double scale = 0.0;
    CHECK(block_error(change, expected, grains, grains, &scale) < 1e-9);
    CHECK(scale > 0.0);
  }
}

TEST_CASE("stiffness: an opening sliding contact's preconditioner terms take the secant 2/3 too") {
  // Grain 1 moved 0.6 mean overlaps away from its neighbour along (1,1,0): that contact's
  // overlap falls below half its value at the last stiffness and below half its increment
  // start (network_model.cpp: Jacobian scaled by 2/3), and with mu = 0.02 and its normal
  // force cut the contact slides. Its preconditioner terms must carry the same 2/3.
  for (PreconditionerMatrix kind : {PreconditionerMatrix::SlipFree, PreconditionerMatrix::Completed}) {
    Packing p = jittered_lattice(0.02, 4);
    NetworkModel m = preconditioned_model(p, kind);
    m.apply_step(p, random_step(m.dofs(), 0.05 * overlap_of(p), 9), 1.0);
    m.evaluate(p, true);
    const ContactForces before = m.contact_forces();
    p.position[1] += 0.6 * overlap_of(p) * Vec3(1.0, 1.0, 0.0).normalized();
    m.evaluate(p, false);
    m.update_statuses();
    m.evaluate(p, true);
    const ContactForces after = m.contact_forces();
    REQUIRE(after.i.size() == before.i.size());  // the same contacts, in the same order
    // The contacts whose overlap more than halved (their increment start is the lattice's
    // uniform overlap, which they also fell below half of).
    std::vector<double> secant(after.i.size(), 1.0);
    int opening = 0;
    for (std::size_t c = 0; c < after.i.size(); ++c)
      if (after.overlap[c] < 0.5 * before.overlap[c] && after.overlap[c] < 0.5 * overlap_of(p)) {
        secant[c] = 2.0 / 3.0;
        ++opening;
      }
    REQUIRE(opening > 0);
    int sliding = 0;
    const Eigen::MatrixXd expected =
        expected_change(m, p, kind, sliding, [&](std::size_t c) { return secant[c]; });
    REQUIRE(sliding > 0);
    const Eigen::MatrixXd change = Eigen::MatrixXd(m.preconditioner_stiffness() - m.stiffness());
    const std::vector<int> grains = grain_dofs(m, p.size());
    CHECK(block_error(change, expected, grains, grains) < 1e-9);
  }
}

TEST_CASE("stiffness: one contact's local Jacobian (stick and slip) matches finite differences") {
  PairParams law;
  law.modulus = 7.7e10;
  law.eff_radius = 0.25 * kDiameter;
  law.tangential_ratio = 0.82;
  law.friction = 0.3;
  const double R = 0.5 * kDiameter;
  const double h0 = 2e-6;
  IncrementStart st;
  st.n0 = Vec3(1, 0.1, -0.2).normalized();
  st.r0 = (kDiameter - h0) * st.n0;
  st.h0 = h0;
  st.t0 = 0.05 * Vec3(0.1, 0.3, 0.7).cross(st.n0);  // N, in the tangent plane
  const Vec3 r = st.r0 + 1e-7 * Vec3(0.5, -0.3, 0.8);
  const Vec3 ti(1e-4, -2e-4, 3e-4), tj(-2e-4, 1e-4, 2e-4);
  for (SlipStatus status : {SlipStatus::Stick, SlipStatus::Slip}) {
    st.status = status;
    ContactJacobian J;
    evaluate_contact(law, R, R, r, ti, tj, st, StatusRule::Fixed, &J);
    auto out = [&](const Vec3& rr, const Vec3& a, const Vec3& b) {
      const ContactState s = evaluate_contact(law, R, R, rr, a, b, st, StatusRule::Fixed, nullptr);
      Eigen::Matrix<double, 9, 1> v;
      v << s.force, s.moment_i, s.moment_j;
      return v;
    };
    ContactJacobian Jfd;
    for (int c = 0; c < 9; ++c) {
      const double step = c < 3 ? 1e-11 : 1e-8;
      Vec3 dr = Vec3::Zero(), da = Vec3::Zero(), db = Vec3::Zero();
      (c < 3 ? dr : c < 6 ? da : db)[c % 3] = step;
      Jfd.col(c) = (out(r + dr, ti + da, tj + db) - out(r - dr, ti - da, tj - db)) / (2 * step);
    }
    for (int rb = 0; rb < 3; ++rb)
      for (int cb = 0; cb < 3; ++cb) {
        const Mat3 A = J.block<3, 3>(3 * rb, 3 * cb), B = Jfd.block<3, 3>(3 * rb, 3 * cb);
        const double ref = std::max(B.cwiseAbs().maxCoeff(), 1e-30);
        INFO("status " << int(status) << " block " << rb << "," << cb << "\n" << A << "\n--\n" << B);
        CHECK((A - B).cwiseAbs().maxCoeff() < 1e-6 * ref);
      }
  }
}

TEST_CASE("stiffness checker: passes the assembled K~ along random directions, names a wrong block") {
  // mu = 0.3 (translations, rotations and the cell): the assembled stiffness agrees with
  // the differences to ~1e-8 along every direction; a copy with the cell rows 2 % too
  // stiff fails, on the cell block only.
  Packing p = jittered_lattice(0.3, 5);
  NetworkModel m(p, kPressure, 0.1);
  m.begin_increment(p);
  m.evaluate(p, true);
  const StiffnessChecker checker;
  const StiffnessCheckReport good = checker.check(m, p, m.stiffness(), 3);
  REQUIRE(good.probes.size() == 6);  // 3 random directions and the 3 cell columns
  CHECK(good.dofs == m.dofs());
  CHECK(good.max_relative_error < 1e-5);
  SparseMatrix wrong = m.stiffness();
  for (int k = 0; k < wrong.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(wrong, k); it; ++it)
      if (it.row() >= m.cell_dof()) it.valueRef() *= 1.02;
  const StiffnessCheckReport bad = checker.check(m, p, wrong, 3);
  CHECK(bad.max_relative_error > 1e-3);
  for (const StiffnessProbe& q : bad.probes) {
    CHECK(q.cell_error == doctest::Approx(0.02 / 1.02).epsilon(1e-3));
    CHECK(q.translation_error < 1e-5);
    CHECK(q.rotation_error < 1e-5);
    CHECK(q.worst_dof >= m.cell_dof());
  }
  // The checker leaves the configuration as it found it.
  const Eigen::VectorXd f0 = m.residual();
  m.evaluate(p, false);
  CHECK((m.residual() - f0).norm() == 0.0);
}

TEST_CASE("backbone stiffness: rattlers are no unknowns, one grain is pinned, a lattice has no strain coupling") {
  // A Bravais lattice deforms affinely: a homogeneous strain leaves every grain balanced,
  // so the strain columns Xi (grain rows of the cell columns) vanish, and the grains'
  // block of a compressed FCC lattice (mu = 0) is symmetric positive definite.
  Packing lattice = test::fcc_lattice(2, kDiameter, 0.998 * kDiameter);
  lattice.material.friction = 0.0;
  const double P = stress_tensor(lattice, compute_static_forces(lattice)).trace() / 3.0;
  const BackboneStiffness s = assemble_backbone_stiffness(lattice, P);
  CHECK(s.rattlers == 0);
  CHECK(s.symmetric);
  CHECK(s.dofs() == 3 * (lattice.size() - 1) + 3);  // one grain pinned
  REQUIRE(s.pinned >= 0);
  CHECK(s.translation_dof[s.pinned] == -1);
  const double scale = Eigen::MatrixXd(s.stiffness).cwiseAbs().maxCoeff();
  CHECK(s.strain_columns().cwiseAbs().maxCoeff() < 1e-9 * scale);
  CHECK(s.cell_block().diagonal().minCoeff() > 0.0);
  const Eigen::MatrixXd Kgg = Eigen::MatrixXd(s.grain_block());
  CHECK((Kgg - Kgg.transpose()).cwiseAbs().maxCoeff() < 1e-12 * scale);
  CHECK(Eigen::LLT<Eigen::MatrixXd>(Kgg).info() == Eigen::Success);

  // A jittered lattice (mu = 0.3) with one grain moved out of contact: that grain is a
  // rattler and has no unknowns, the others have six.
  Packing p = jittered_lattice(0.3, 7);
  p.radius[3] *= 0.9;  // too small to touch its neighbours
  const BackboneStiffness f = assemble_backbone_stiffness(p, P);
  CHECK(f.rattlers == 1);
  CHECK_FALSE(f.active[3]);
  CHECK(f.translation_dof[3] == -1);
  CHECK(f.rotation_dof[3] == -1);
  CHECK(f.dofs() == 6 * (p.size() - 1) - 3 + 3);
  CHECK(f.rotation_dof[f.pinned] >= 0);  // the pinned grain keeps its rotations
}
