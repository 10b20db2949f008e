// The homogeneous-strain predictors (lib/predict, paper II section III.D): exact for a
// crystal, the reference state's own z and P at its own Phi, and on a disordered packing
// the contacts a brute-force count of the rescaled distances finds.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "approx.hpp"
#include "contact/static_forces.hpp"
#include "io/state_io.hpp"
#include "lattice.hpp"
#include "model/errors.hpp"
#include "predict/homogeneous_strain.hpp"

using namespace granpack;
using test::rel;

namespace {

constexpr double kDiameter = 1e-3;  // a, m

// FCC at nearest-neighbour distance d, grains of diameter a: 12 contacts per grain, each
// with N(a - d) (eq. 1, R* = a/4), branch length d, volume d^3 / sqrt(2) per grain:
//   P = (1 / (3 V)) sum_c N d = 2 sqrt(2) N / d^2,   Phi = pi sqrt(2) a^3 / (6 d^3).
double fcc_pressure(const Material& m, double d) {
  const double h = kDiameter - d;
  if (h <= 0.0) return 0.0;
  const double N = (2.0 / 3.0) * m.effective_modulus() * std::sqrt(0.25 * kDiameter * h) * h;
  return 2.0 * std::sqrt(2.0) * N / (d * d);
}
double fcc_phi(double d) { return M_PI * std::sqrt(2.0) * std::pow(kDiameter / d, 3) / 6.0; }

// Contacts of `p` with every distance multiplied by lambda, by a count over all pairs.
long brute_force_contacts(const Packing& p, double lambda) {
  long c = 0;
  for (int i = 0; i < p.size(); ++i)
    for (int j = i + 1; j < p.size(); ++j)
      if (lambda * p.separation(i, j).norm() < p.radius[i] + p.radius[j]) ++c;
  return c;
}

}  // namespace

TEST_CASE("predict: homogeneous shrinking and expansion of an FCC lattice are exact") {
  const double d0 = kDiameter * (1.0 - 1e-3);
  Packing p = test::fcc_lattice(3, kDiameter, d0);
  const int n = p.size();
  HomogeneousStrainPredictor pred(p);
  CHECK(pred.reference_phi() == rel(fcc_phi(d0), 1e-14));

  // The reference itself, then shrinking (Phi up) and expansion (Phi down, contacts kept).
  for (double factor : {1.0, 1.002, 1.01, 0.999}) {
    const double phi = factor * pred.reference_phi();
    const StrainPrediction s = pred.at_phi(phi);
    const double d = d0 * std::cbrt(pred.reference_phi() / phi);
    CAPTURE(factor);
    CHECK(s.phi == rel(phi, 1e-14));
    CHECK(s.lambda == rel(d / d0, 1e-14));
    CHECK(s.contacts == 6L * n);
    CHECK(s.z == 12.0);
    CHECK(s.closed == 0);
    CHECK(s.opened == 0);
    CHECK(s.pressure == rel(fcc_pressure(p.material, d), 1e-10));
    CHECK(s.kappa == rel(std::pow(p.material.effective_modulus() / s.pressure, 2.0 / 3.0), 1e-12));
  }

  // A pressure target: the lattice at the spacing with that pressure (found here by
  // bisection on the closed form), and back.
  const double target = 1e7;
  double lo = 0.9 * kDiameter, hi = kDiameter;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (fcc_pressure(p.material, mid) > target ? lo : hi) = mid;
  }
  const StrainPrediction s = pred.at_pressure(target);
  CHECK(s.pressure == rel(target, 1e-10));
  CHECK(s.phi == rel(fcc_phi(lo), 1e-11));
  CHECK(pred.at_phi(s.phi).pressure == rel(target, 1e-10));

  // Expanded until the contacts open at d = a: no force, no contact, all 6 n opened.
  const StrainPrediction open = pred.at_phi(fcc_phi(kDiameter) * (1.0 - 1e-9));
  CHECK(open.contacts == 0);
  CHECK(open.opened == 6L * n);
  CHECK(open.pressure == 0.0);
  CHECK(open.kappa == 0.0);
  const StrainPrediction still = pred.at_phi(fcc_phi(kDiameter) * (1.0 + 1e-9));
  CHECK(still.contacts == 6L * n);
  CHECK(still.pressure > 0.0);
}

TEST_CASE("predict: gaps of an open lattice close at the solid fraction where lambda d = a") {
  // FCC with gaps of 1e-3 a between nearest neighbours: no contact, no pressure, until the
  // distances shrink by a / d0; the second shell (sqrt(2) d) stays open.
  const double d0 = kDiameter * (1.0 + 1e-3);
  Packing p = test::fcc_lattice(3, kDiameter, d0);
  const int n = p.size();
  HomogeneousStrainPredictor pred(p);
  const StrainPrediction ref = pred.at_phi(pred.reference_phi());
  CHECK(ref.contacts == 0);
  CHECK(ref.pressure == 0.0);
  const double phi_touch = fcc_phi(kDiameter);
  CHECK(pred.at_phi(phi_touch * (1.0 - 1e-9)).contacts == 0);
  const StrainPrediction closed = pred.at_phi(phi_touch * (1.0 + 1e-9));
  CHECK(closed.contacts == 6L * n);
  CHECK(closed.closed == 6L * n);
  CHECK(closed.z == 12.0);
  // A small pressure: just past touching, at the closed-form spacing.
  const StrainPrediction s = pred.at_pressure(1e4);
  CHECK(s.pressure == rel(1e4, 1e-9));
  CHECK(s.phi > phi_touch);
  CHECK(s.closed == 6L * n);
  CHECK(fcc_pressure(p.material, d0 * s.lambda) == rel(1e4, 1e-9));

  // Gaps of 3 % of a, wider than the pairs listed at first (2 %): a pressure target is
  // bracketed by widening the list, on the first call.
  const double d_wide = kDiameter * 1.03;
  Packing wide = test::fcc_lattice(3, kDiameter, d_wide);
  HomogeneousStrainPredictor far(wide);
  const StrainPrediction w = far.at_pressure(1e4);
  CHECK(w.pressure == rel(1e4, 1e-9));
  CHECK(fcc_pressure(wide.material, d_wide * w.lambda) == rel(1e4, 1e-9));
  CHECK(w.closed == 6L * n);

  // Gaps of 5e-10 a count as contacts within a contact tolerance of 1e-9 a (the pushed
  // rattlers of z^II), with no force; not within the default (overlap > 0).
  Packing near = test::fcc_lattice(3, kDiameter, kDiameter * (1.0 + 5e-10));
  HomogeneousStrainOptions o;
  o.contact_tolerance = 1e-9;
  HomogeneousStrainPredictor strict(near), tolerant(near, o);
  CHECK(strict.at_phi(strict.reference_phi()).contacts == 0);
  const StrainPrediction t = tolerant.at_phi(tolerant.reference_phi());
  CHECK(t.contacts == 6L * n);
  CHECK(t.opened == 0);
  CHECK(t.pressure == 0.0);
  CHECK(tolerant.at_phi(tolerant.reference_phi() * (1.0 - 1e-8)).opened == 6L * n);
}

TEST_CASE("predict: a disordered packing, against its own z and P and a count of all pairs") {
  const Packing p = read_state(std::string(GRANPACK_TEST_DATA) + "/D-n150-seed4-10kPa.gps");
  HomogeneousStrainPredictor pred(p);

  // At its own Phi: its touching pairs, and the trace of eq. (5) of its elastic forces
  // (the tangential forces are orthogonal to the branch vectors: no part of the trace).
  const ContactForces f = compute_static_forces(p);
  Packing still = p;
  for (auto& u : still.velocity) u.setZero();
  const double p_elastic = stress_tensor(still, f).trace() / 3.0;
  const StrainPrediction self = pred.at_phi(pred.reference_phi());
  CHECK(self.contacts == static_cast<long>(f.size()));
  CHECK(self.closed == 0);
  CHECK(self.opened == 0);
  CHECK(self.pressure == rel(p_elastic, 1e-12));
  CHECK(self.pressure == rel(1e4, 2e-4));  // the state is an equilibrium at 10 kPa

  // Shrinking and expansion: the contacts of the rescaled distances (past the first
  // gathered gap at 8 % up), P growing with Phi, and a pressure target found back.
  long last_contacts = -1;
  double last_pressure = -1.0;
  for (double factor : {0.99, 0.99999, 1.0, 1.00001, 1.001, 1.01, 1.08}) {
    const StrainPrediction s = pred.at_phi(factor * pred.reference_phi());
    CAPTURE(factor);
    CHECK(s.contacts == brute_force_contacts(p, s.lambda));
    CHECK(s.contacts >= last_contacts);
    CHECK(s.pressure >= last_pressure);
    last_contacts = s.contacts;
    last_pressure = s.pressure;
    if (s.pressure == 0.0) continue;  // expanded past its last contact
    const StrainPrediction back = pred.at_pressure(s.pressure);
    CHECK(back.phi == rel(s.phi, 1e-11));
    CHECK(back.contacts == s.contacts);
  }
  // More contacts close on shrinking than the reference had open, fewer stay on expansion.
  CHECK(pred.at_phi(1.01 * pred.reference_phi()).closed > 0);
  CHECK(pred.at_phi(0.99999 * pred.reference_phi()).opened > 0);
  CHECK(pred.at_phi(0.99 * pred.reference_phi()).contacts == 0);
  CHECK(pred.at_phi(0.99 * pred.reference_phi()).opened == static_cast<long>(f.size()));
}

TEST_CASE("predict: bad targets and states are refused with the value and the range") {
  Packing p = test::fcc_lattice(4, kDiameter, kDiameter * (1.0 - 1e-3));
  HomogeneousStrainPredictor pred(p);
  CHECK_THROWS_WITH_AS(pred.at_phi(0.0), doctest::Contains("phi = 0"), InputError);
  CHECK_THROWS_WITH_AS(pred.at_phi(1.2), doctest::Contains("must be in (0, 1)"), InputError);
  CHECK_THROWS_WITH_AS(pred.at_pressure(-5.0), doctest::Contains("must be > 0"), InputError);
  // Beyond what halving the distances gives (overlaps of a half diameter).
  CHECK_THROWS_WITH_AS(pred.at_pressure(1e15), doctest::Contains("not reached"), InputError);
  HomogeneousStrainOptions o;
  o.initial_gap = 0.0;
  CHECK_THROWS_WITH_AS(HomogeneousStrainPredictor pred_o(p, o),
                       doctest::Contains("initial_gap = 0"), InputError);
  // A cell too small: below two diameters, a pair has two images within reach.
  Packing small = test::fcc_lattice(1, kDiameter, kDiameter * (1.0 - 1e-3));
  CHECK_THROWS_WITH_AS(HomogeneousStrainPredictor pred_s(small), doctest::Contains("too small"),
                       InputError);
  Packing empty;
  CHECK_THROWS_WITH_AS(HomogeneousStrainPredictor pred_e(empty), doctest::Contains("empty packing"),
                       InputError);
}
