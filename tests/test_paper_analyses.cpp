// Paper analyses of issue 3: P(f), g(r), z^I(h) / z^II(h) with rattler pushing, elastic
// energy w~ and Z~(5/3) (eqs. (12)-(13)), Delta Phi_irr and Delta w~_ext (eq. (14)).
// Hand-built FCC lattices whose contacts and shells are known exactly.
#include <doctest/doctest.h>

#include "approx.hpp"
#include "lattice.hpp"

#include <cmath>
#include <random>
#include <vector>

#include "analysis/backbone.hpp"
#include "analysis/cycle_irreversibility.hpp"
#include "analysis/elastic_energy.hpp"
#include "analysis/force_distribution.hpp"
#include "analysis/gap_coordination.hpp"
#include "analysis/pair_correlation.hpp"
#include "analysis/state_report.hpp"
#include "contact/hertz_mindlin.hpp"
#include "contact/static_forces.hpp"
#include "model/errors.hpp"

using namespace granpack;
using granpack::test::approx;
using granpack::test::rel;

namespace {

constexpr double kA = 1e-3;  // diameter a, m

Packing fcc(int cells, double spacing, double friction = 0.0) {
  Packing p = granpack::test::fcc_lattice(cells, kA, spacing);
  p.material.friction = friction;
  return p;
}

// FCC under pressure P with mu = 0: N(h) = P d^2 / (2 sqrt 2), d = a - h, Hertz eq. (1).
double fcc_spacing(const Material& mat, double pressure, double d_start) {
  double d = d_start;
  for (int it = 0; it < 200; ++it) {
    const double N = pressure * d * d / (2.0 * std::sqrt(2.0));
    const double h = std::pow(3.0 * N / (mat.effective_modulus() * std::sqrt(kA)), 2.0 / 3.0);
    d = kA - h;
  }
  return d;
}

double mean_stress(const Packing& p) {
  return stress_tensor(p, compute_static_forces(p)).trace() / 3.0;
}

}  // namespace

TEST_CASE("analysis: P(f) of a uniform FCC lattice is one bin at f = 1 integrating to 1") {
  const Packing p = fcc(3, kA * (1.0 - 1e-3));
  const ContactForces f = compute_static_forces(p);
  const ForceDistribution d = force_distribution(p, f);
  CHECK(d.n_contacts == 6 * p.size());
  CHECK(d.n_beyond == 0);
  REQUIRE(d.bins.size() == 61);
  double integral = 0.0;
  for (const ForceHistogramBin& b : d.bins) {
    integral += b.density * b.width;
    if (std::abs(b.f_center - 1.0) < 1e-9) {
      CHECK(b.count == d.n_contacts);
      CHECK(b.density == rel(10.0, 1e-12));  // 1 / w
    } else {
      CHECK(b.count == 0);
    }
  }
  CHECK(integral == rel(1.0, 1e-12));
  CHECK(d.bins[0].width == rel(0.05, 1e-12));

  ForceDistributionOptions bad;
  bad.bin_width = 0.0;
  CHECK_THROWS_AS(bad.validate(), InputError);
}

TEST_CASE("analysis: P(f) by hand, with contacts beyond f_max") {
  ContactForces f;
  const double forces[] = {2.0, 2.0, 4.0, 12.0};  // <N> = 5: f = 0.4, 0.4, 0.8, 2.4
  for (double n : forces) {
    f.i.push_back(0);
    f.j.push_back(1);
    f.normal_force.push_back(n);
  }
  Backbone b;
  b.contact_active.assign(4, 1);
  ForceDistributionOptions o;
  o.bin_width = 0.5;
  o.f_max = 2.0;  // bins centred 0, 0.5, 1, 1.5, 2; the last ends at 2.25
  const ForceDistribution d = force_distribution(f, b, o);
  CHECK(d.mean_normal == rel(5.0, 1e-15));
  CHECK(d.n_contacts == 4);
  CHECK(d.n_beyond == 1);
  REQUIRE(d.bins.size() == 5);
  CHECK(d.bins[1].count == 2);  // 0.4 in [0.25, 0.75)
  CHECK(d.bins[1].density == rel(2.0 / (4 * 0.5), 1e-15));
  CHECK(d.bins[2].count == 1);  // 0.8 in [0.75, 1.25)
  CHECK(d.bins[0].count + d.bins[3].count + d.bins[4].count == 0);
}

TEST_CASE("analysis: g(r) of FCC peaks at r = d with 12 neighbours, then 6 more at sqrt(2) d") {
  const double d = kA * (1.0 - 1e-3);
  const Packing p = fcc(4, d);
  PairCorrelationOptions o;
  o.r_max = 2.5;
  o.phi0 = 0.5;
  const PairCorrelation g = pair_correlation(p, o);
  REQUIRE(g.bins.size() == 250);
  CHECK(g.diameter == rel(kA, 1e-12));
  CHECK(g.scale == rel(std::cbrt(p.solid_fraction() / 0.5), 1e-12));
  const int first = static_cast<int>(d / kA / 0.01);  // bin holding r = d
  int first_nonzero = -1;
  for (int b = 0; b < static_cast<int>(g.bins.size()); ++b)
    if (g.bins[b].count > 0 && first_nonzero < 0) first_nonzero = b;
  CHECK(first_nonzero == first);
  CHECK(g.bins[first].count == 6 * p.size());
  CHECK(g.bins[first].r_star == rel(g.bins[first].r * g.scale, 1e-12));
  // Coordination integral: (n - 1)/Omega sum g V_shell = 2 count / n = 12.
  const double omega = p.cell.volume() / (kA * kA * kA);
  double integral = 0.0;
  for (int b = 0; b <= first; ++b) {
    const double lo = b * 0.01, hi = lo + 0.01;
    integral += (p.size() - 1.0) / omega * g.bins[b].g * (4.0 * M_PI / 3.0) * (hi * hi * hi - lo * lo * lo);
  }
  CHECK(integral == rel(12.0, 1e-12));
  CHECK(g.bins[120].cumulative == rel(12.0, 1e-15));  // r < 1.21 a
  const int second = static_cast<int>(std::sqrt(2.0) * d / kA / 0.01);
  CHECK(g.bins[second].count == 3 * p.size());
  CHECK(g.bins[second].cumulative == rel(18.0, 1e-15));

  PairCorrelationOptions too_far;
  too_far.r_max = 3.0;  // half the cell is 2.83 a
  CHECK_THROWS_AS(pair_correlation(p, too_far), InputError);
}

TEST_CASE("analysis: g(r) -> 1 for an ideal gas at large r") {
  Packing p;
  const int n = 2000;
  p.resize(n);
  p.cell.length = Vec3::Constant(10.0 * kA);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 10.0 * kA);
  for (int k = 0; k < n; ++k) {
    p.position[k] = Vec3(u(rng), u(rng), u(rng));
    p.radius[k] = 0.5 * kA;
  }
  const PairCorrelation g = pair_correlation(p);  // r_max = 3 a, dr = 0.01 a
  double mean = 0.0;
  int count = 0;
  for (const PairCorrelationBin& b : g.bins)
    if (b.r > 2.0) {
      mean += b.g;
      ++count;
      CHECK(std::abs(b.g - 1.0) < 0.15);
    }
  CHECK(std::abs(mean / count - 1.0) < 0.01);
}

TEST_CASE("analysis: z(h) of FCC steps from 12 to 18 at the second shell, h = sqrt(2) d - a") {
  const double d = kA * (1.0 - 1e-3);
  const Packing p = fcc(4, d);
  const GapCoordination z = gap_coordination(p);  // h_max 0.5 a, step 0.001 a
  REQUIRE(z.h.size() == 501);
  const double step = std::sqrt(2.0) * d / kA - 1.0;  // 0.41280 a
  for (std::size_t k = 0; k < z.h.size(); ++k) {
    const double expected = z.h[k] < step ? 12.0 : 18.0;
    CHECK(z.z[k] == rel(expected, 1e-15));
  }
  CHECK(z.z[412] == rel(12.0, 1e-15));
  CHECK(z.z[413] == rel(18.0, 1e-15));
  CHECK(z.h_star[100] == rel(z.h[100], 1e-12));  // phi0 = 0: no rescaling

  GapCoordinationOptions o;
  o.phi0 = 0.6;
  const GapCoordination zs = gap_coordination(p, o);
  const double s = std::cbrt(p.solid_fraction() / 0.6);
  CHECK(zs.h_star[100] == rel(s * (1.0 + 0.1) - 1.0, 1e-12));
}

namespace {

// FCC cage: spacing 1.05 a (no contacts), every grain moved at random by <= 0.01 a per
// axis so that no pocket is symmetric, and grain `k0` shrunk to radius 0.3 a.
Packing cage(int k0) {
  Packing p = fcc(4, 1.05 * kA, 0.3);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.01 * kA, 0.01 * kA);
  for (Vec3& x : p.position) x += Vec3(u(rng), u(rng), u(rng));
  p.radius[k0] = 0.3 * kA;
  return p;
}

double min_gap(const Packing& p, int i) {
  double g = HUGE_VAL;
  for (int k = 0; k < p.size(); ++k)
    if (k != i)
      g = std::min(g, p.cell.minimum_image(p.position[k] - p.position[i]).norm() - p.radius[i] -
                          p.radius[k]);
  return g;
}

}  // namespace

TEST_CASE("analysis: a rattler pushed in its cage ends with exactly 3 contacts, no overlap") {
  const int k0 = 37;
  const Packing p = cage(k0);
  std::vector<char> rattler(p.size(), 0);
  rattler[k0] = 1;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    CAPTURE(seed);
    RattlerPushOptions o;
    o.seed = seed;
    const RattlerPushResult r = push_rattlers(p, rattler, o);
    CHECK(r.n_rattlers == 1);
    CHECK(r.n_stable == 1);
    CHECK(r.n_unsettled == 0);
    CHECK(r.contacts[k0] == 3);
    CHECK(r.contacts[0] == -1);
    CHECK(r.max_overlap_increase < 1e-12);
    CHECK(min_gap(r.packing, k0) > -1e-12 * kA);
    const double moved = p.cell.minimum_image(r.packing.position[k0] - p.position[k0]).norm();
    CHECK(moved > 0.1 * kA);
    CHECK(moved < 0.5 * kA);
    for (int k = 0; k < p.size(); ++k)
      if (k != k0) CHECK(r.packing.position[k] == p.position[k]);

    // z^II(0) - z^I(0) = 2 * 3 / n: the three new contacts.
    const GapCoordination z1 = gap_coordination(p), z2 = gap_coordination(r.packing);
    CHECK(z1.z[0] == 0.0);
    CHECK(z2.z[0] == rel(6.0 / p.size(), 1e-12));
  }
}

TEST_CASE("analysis: rattlers pushed one after another become obstacles to each other") {
  Packing p = cage(37);
  p.radius[38] = 0.3 * kA;
  p.radius[80] = 0.3 * kA;
  std::vector<char> rattler(p.size(), 0);
  rattler[37] = rattler[38] = rattler[80] = 1;
  const RattlerPushResult r = push_rattlers(p, rattler);
  CHECK(r.n_rattlers == 3);
  CHECK(r.n_stable + r.n_unsettled == 3);
  CHECK(r.max_overlap_increase < 1e-12);
  for (int k : {37, 38, 80}) {
    CHECK(min_gap(r.packing, k) > -1e-12 * kA);
    CHECK(r.contacts[k] >= 3);
  }
}

TEST_CASE("analysis: elastic energy (2/5) N h + T^2/(2 K_T) and Z~(5/3) by hand") {
  const double h = 1e-3 * kA;
  Packing p = fcc(3, kA - h, 0.3);
  ContactForces f = compute_static_forces(p);
  const double N = f.normal_force[0];
  CHECK(N == rel(p.material.effective_modulus() * std::sqrt(kA) / 3.0 * std::pow(h, 1.5), 1e-9));
  const Backbone b = find_backbone(p, f);
  ElasticEnergy e = elastic_energy(p, f, b);
  const int nc = 6 * p.size();
  CHECK(e.W_normal_joule == rel(nc * 0.4 * N * h, 1e-9));
  CHECK(e.W_tangential_joule == 0.0);
  CHECK(e.Z53_tilde == rel(1.0, 1e-12));
  CHECK(e.Z53 == rel(1.0, 1e-12));
  CHECK(e.w_tilde == rel(e.W_el_joule / (p.size() * p.material.effective_modulus() * std::pow(kA, 3)), 1e-12));
  CHECK(w_tilde(p, f, b) == e.w_tilde);
  CHECK(Z53_tilde(p, f, b) == e.Z53_tilde);

  // Tangential force |T| = r N on every other contact: K_T = alpha_T K_N(h).
  const double r = 0.2, alpha = p.material.tangential_ratio();
  for (std::size_t c = 0; c < f.size(); c += 2)
    f.tangential[c] = r * N * f.normal[c].unitOrthogonal();
  e = elastic_energy(p, f, b);
  const double kt = alpha * hertz_normal_stiffness(p.material.effective_modulus(), kA / 4.0, h);
  CHECK(e.W_tangential_joule == rel(0.5 * nc * (r * N) * (r * N) / (2.0 * kt), 1e-9));
  // Eq. (13): the factor 1 + 5 r^2 / (6 alpha_T) on half of the contacts.
  CHECK(e.Z53_tilde == rel(1.0 + 0.5 * 5.0 * r * r / (6.0 * alpha), 1e-12));
  // ... is the ratio of the tangential to the normal energy.
  CHECK(e.W_tangential_joule / e.W_normal_joule == rel(0.5 * 5.0 * r * r / (6.0 * alpha), 1e-9));
}

TEST_CASE("analysis: eq. (12) relates w~ to Z~(5/3), z, Phi, kappa up to O(h/a)") {
  for (double h_rel : {1e-4, 1e-3, 1e-2}) {
    CAPTURE(h_rel);
    const double h = h_rel * kA, d = kA - h;
    Packing p = fcc(3, d, 0.3);
    ContactForces f = compute_static_forces(p);
    for (std::size_t c = 0; c < f.size(); c += 3)  // some friction: eq. (13)'s factor
      f.tangential[c] = 0.25 * f.normal_force[c] * f.normal[c].unitOrthogonal();
    const Backbone b = find_backbone(p, f);
    const ElasticEnergy e = elastic_energy(p, f, b);
    const double P = stress_tensor(p, f).trace() / 3.0;
    const double kappa = reduced_stiffness(p.material, P);
    const double rhs = w_tilde_eq12(e.Z53_tilde, b.coordination(), p.solid_fraction(), kappa);
    // Eq. (7) takes branch lengths equal to a; here they are d: rhs = lhs (d/a)^(5/3).
    CHECK(rhs == rel(e.w_tilde * std::pow(d / kA, 5.0 / 3.0), 1e-9));
    CHECK(std::abs(rhs / e.w_tilde - 1.0) < 2.0 * h_rel);
  }
}

TEST_CASE("analysis: Delta Phi_irr vanishes on an elastic (mu = 0) FCC pressure cycle") {
  std::vector<BranchPoint> up, down;
  Material mat;
  mat.friction = 0.0;
  std::vector<double> levels;
  for (int k = 0; k <= 8; ++k) levels.push_back(1e4 * std::pow(10.0, 0.5 * k));
  double d = kA;
  for (double P : levels) {  // compression: each state from the previous spacing
    d = fcc_spacing(mat, P, d);
    const Packing p = fcc(3, d);
    const double sigma = mean_stress(p);
    CHECK(sigma == rel(P, 1e-10));
    up.push_back({sigma, p.solid_fraction()});
  }
  for (auto it = levels.rbegin(); it != levels.rend(); ++it) {  // decompression
    d = fcc_spacing(mat, *it, d);
    const Packing p = fcc(3, d);
    down.push_back({mean_stress(p), p.solid_fraction()});
  }
  const CycleIrreversibility c = cycle_irreversibility(up, down, mat.effective_modulus());
  REQUIRE(c.points.size() == levels.size());
  for (const PhiDifference& x : c.points) {
    CHECK(std::abs(x.delta_phi) < 1e-14);
    CHECK(!x.interpolated);
  }
  CHECK(std::abs(c.delta_w_ext) < 1e-20);
  // The lattice does compact with P: Phi = pi sqrt(2) a^3 / (6 d^3).
  CHECK(c.points.back().phi_up > c.points.front().phi_up + 1e-3);
}

TEST_CASE("analysis: Delta w~_ext of eq. (14) on a hand-made table, with log-P interpolation") {
  const double E = 1e10;
  const std::vector<BranchPoint> up = {{2e6, 0.61}, {1e6, 0.60}, {4e6, 0.62}};
  const std::vector<BranchPoint> down = {{4e6, 0.6206}, {1e6, 0.6002}, {2e6, 0.6103}};
  const CycleIrreversibility c = cycle_irreversibility(up, down, E);
  REQUIRE(c.points.size() == 3);
  CHECK(c.points[0].pressure == 1e6);
  CHECK(c.points[0].delta_phi == rel(2e-4, 1e-9));
  CHECK(c.points[1].delta_phi == rel(3e-4, 1e-9));
  CHECK(c.points[2].delta_phi == rel(6e-4, 1e-9));
  auto q = [](double dphi, double phi_up) {
    const double phi = phi_up + 0.5 * dphi;
    return dphi / (phi * phi);
  };
  const double integral = 0.5 * (q(2e-4, 0.60) + q(3e-4, 0.61)) * 1e6 +
                          0.5 * (q(3e-4, 0.61) + q(6e-4, 0.62)) * 2e6;
  CHECK(c.delta_w_ext == rel(M_PI / 6.0 * integral / E, 1e-12));
  CHECK(c.delta_w_ext > 0.0);  // denser on the way down: energy fed in

  // Down branch without the 2 MPa level: linear in log P, midway between 1 and 4 MPa.
  const std::vector<BranchPoint> sparse = {{1e6, 0.6002}, {4e6, 0.6206}};
  const CycleIrreversibility s = cycle_irreversibility(up, sparse, E);
  REQUIRE(s.points.size() == 3);
  CHECK(s.points[1].interpolated);
  CHECK(s.points[1].phi_down == rel(0.5 * (0.6002 + 0.6206), 1e-12));

  // Pressure levels off by round-off still match.
  const std::vector<BranchPoint> fuzzy = {{1e6 * (1 + 1e-9), 0.6002}, {2e6 * (1 - 1e-9), 0.6103},
                                          {4e6, 0.6206}};
  const CycleIrreversibility fz = cycle_irreversibility(up, fuzzy, E);
  REQUIRE(fz.points.size() == 3);
  CHECK(!fz.points[1].interpolated);
  CHECK(fz.points[1].delta_phi == rel(3e-4, 1e-9));

  CHECK_THROWS_AS(cycle_irreversibility(up, {{1e8, 0.6}, {2e8, 0.6}}, E), InputError);
  CHECK_THROWS_AS(cycle_irreversibility(up, {{1e6, 0.6}, {1e6, 0.61}}, E), InputError);
  CHECK_THROWS_AS(cycle_irreversibility(up, down, -1.0), InputError);
}
