// Per-state analysis: backbone and rattlers, force statistics, state report.
// Hand-built simple cubic lattices whose contact counts are known exactly.
#include <doctest/doctest.h>

#include "approx.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>
#include <string>

#include "analysis/backbone.hpp"
#include "analysis/force_statistics.hpp"
#include "analysis/state_report.hpp"
#include "contact/hertz_mindlin.hpp"
#include "contact/static_forces.hpp"
#include "model/errors.hpp"
#include "model/packing.hpp"

using namespace granpack;

namespace {

constexpr double kDiameter = 1e-3;                 // a, m
constexpr double kOverlap = 1e-3 * kDiameter;      // h, m
constexpr double kSpacing = kDiameter - kOverlap;  // d = a - h, m

// Simple cubic lattice of m^3 sites, spacing d = a - h, in a periodic cube of side m d:
// every grain touches its 6 axis neighbours with overlap h. Sites where keep(x, y, z) is
// false are left empty.
Packing cubic_lattice(int m, double friction,
                      const std::function<bool(int, int, int)>& keep = nullptr) {
  Packing p;
  p.material.friction = friction;
  p.cell.length = Vec3::Constant(m * kSpacing);
  for (int x = 0; x < m; ++x)
    for (int y = 0; y < m; ++y)
      for (int z = 0; z < m; ++z) {
        if (keep && !keep(x, y, z)) continue;
        p.position.push_back(kSpacing * Vec3(x + 0.5, y + 0.5, z + 0.5));
        p.velocity.push_back(Vec3::Zero());
        p.angular_velocity.push_back(Vec3::Zero());
        p.radius.push_back(0.5 * kDiameter);
      }
  return p;
}

void add_grain(Packing& p, const Vec3& x, double radius) {
  p.position.push_back(x);
  p.velocity.push_back(Vec3::Zero());
  p.angular_velocity.push_back(Vec3::Zero());
  p.radius.push_back(radius);
}

// Hertz force of one lattice contact, eq. (1): N = E~ sqrt(a)/3 h^(3/2).
double lattice_contact_force(const Material& mat) {
  return mat.effective_modulus() * std::sqrt(kDiameter) / 3.0 * std::pow(kOverlap, 1.5);
}

}  // namespace

TEST_CASE("analysis: stress of a simple cubic lattice is n N d / Omega per axis") {
  const int m = 3;
  Packing p = cubic_lattice(m, 0.0);
  const int n = p.size();
  const double N = lattice_contact_force(p.material);
  // One contact per grain per axis, branch d along the axis: sigma_aa = n N d / Omega.
  const double sigma = n * N * kSpacing / p.cell.volume();
  CHECK(sigma == granpack::test::approx(N / (kSpacing * kSpacing)).epsilon(1e-14));

  const StateReport r = analyze_state(p, 0.0);
  for (int a = 0; a < 3; ++a) {
    CHECK(r.stress(a, a) == granpack::test::approx(sigma).epsilon(1e-12));
    for (int b = 0; b < 3; ++b)
      if (a != b) CHECK(std::abs(r.stress(a, b)) < 1e-12 * sigma);
  }
  CHECK(r.pressure == granpack::test::approx(sigma).epsilon(1e-12));
  CHECK(r.kappa == granpack::test::approx(std::pow(p.material.effective_modulus() / sigma, 2.0 / 3.0)));
  CHECK(r.phi == granpack::test::approx(M_PI / 6.0 * std::pow(kDiameter / kSpacing, 3)));
  CHECK(r.forces.mean_normal == granpack::test::approx(N).epsilon(1e-12));
  // Eq. (7), P = z Phi <N> / (pi a^2), holds to O(h/a).
  const double p_eq7 = r.z * r.phi * r.forces.mean_normal / (M_PI * kDiameter * kDiameter);
  CHECK(std::abs(p_eq7 / r.pressure - 1.0) < 2.0 * kOverlap / kDiameter);

  SUBCASE("the kinetic term m u u / Omega enters the stress and the energy") {
    const double u = 1.0;  // m/s: m u^2 / Omega ~ 1e-4 sigma, well above round-off
    p.velocity[4] = Vec3(u, 0.0, 0.0);
    const StateReport rk = analyze_state(p, sigma);
    // The difference of two sums of ~sigma carries their round-off, ~1e-12 sigma.
    const double kinetic = p.mass(4) * u * u / p.cell.volume();
    CHECK(std::abs(rk.stress(0, 0) - sigma - kinetic) < 1e-12 * sigma + 1e-6 * kinetic);
    CHECK(kinetic > 1e-6 * sigma);  // the term is resolvable at all
    CHECK(rk.stress(1, 1) == granpack::test::approx(sigma).epsilon(1e-12));
    const double unit = sigma * std::pow(kDiameter, 3);  // P a^3
    CHECK(rk.equilibrium.kinetic_energy ==
          granpack::test::approx(0.5 * p.mass(4) * u * u / n / unit).epsilon(1e-12));
  }
}

TEST_CASE("analysis: uniform frictionless lattice has Z(2) = 1, M1 = M2 = 0, z = z* = 6") {
  const Packing p = cubic_lattice(3, 0.0);
  const StateReport r = analyze_state(p, 0.0);
  CHECK(r.n == 27);
  CHECK(r.touching == 81);
  CHECK(r.contacts == 81);
  CHECK(r.rattlers == 0);
  CHECK(r.min_contacts == 4);
  CHECK(r.z == granpack::test::approx(6.0).epsilon(1e-15));
  CHECK(r.z_star == granpack::test::approx(6.0).epsilon(1e-15));
  CHECK(r.x0 == 0.0);
  CHECK(r.forces.Z2 == granpack::test::approx(1.0).epsilon(1e-12));
  CHECK(r.forces.M1 == 0.0);
  CHECK(r.forces.M2 == 0.0);
  // Balanced by symmetry, at rest, stress isotropic: an equilibrium state.
  CHECK(r.equilibrium.max_force_residual < 1e-10);
  CHECK(r.equilibrium.max_moment_residual == 0.0);
  CHECK(r.equilibrium.stress_error < 1e-12);
  CHECK(r.equilibrium.kinetic_energy == 0.0);
  CHECK(r.equilibrium.equilibrium);
}

TEST_CASE("analysis: a small loose grain in a hole is a rattler") {
  // 3^3 lattice, centre site emptied and a grain of diameter 0.6 a put there: gap
  // d - 0.8 a > 0 to each of its 6 former neighbours, which keep 5 contacts each.
  Packing p =
      cubic_lattice(3, 0.0, [](int x, int y, int z) { return !(x == 1 && y == 1 && z == 1); });
  add_grain(p, kSpacing * Vec3(1.5, 1.5, 1.5), 0.3 * kDiameter);
  const int loose = p.size() - 1;
  const ContactForces f = compute_static_forces(p);
  CHECK(f.size() == 81 - 6);
  for (double mu : {0.0, 0.3}) {
    CAPTURE(mu);
    const Backbone b = find_backbone(f, p.size(), mu);
    CHECK(b.min_contacts == (mu > 0.0 ? 2 : 4));
    CHECK(b.n_rattlers == 1);
    CHECK(b.is_rattler[loose] == 1);
    CHECK(b.n_contacts == 75);
    CHECK(b.rattler_fraction() == granpack::test::approx(1.0 / 27.0));
    CHECK(b.coordination() == granpack::test::approx(150.0 / 27.0));
    CHECK(b.backbone_coordination() == granpack::test::approx(150.0 / 26.0));
    CHECK(b.backbone_coordination() ==
          granpack::test::approx(b.coordination() / (1.0 - b.rattler_fraction())));
  }
}

TEST_CASE("analysis: a grain left with 3 contacts is a rattler without friction only") {
  // 4^3 lattice without the +x, +y, +z neighbours of grain (0,0,0): it keeps 3 contacts
  // (with its -x, -y, -z neighbours), enough with friction (k_min = 2), not without
  // (k_min = 4). The three removed sites are not neighbours: 3 x 6 = 18 contacts gone.
  auto keep = [](int x, int y, int z) {
    return !((x == 1 && y == 0 && z == 0) || (x == 0 && y == 1 && z == 0) ||
             (x == 0 && y == 0 && z == 1));
  };
  const int origin = 0;  // site (0,0,0) is the first one kept
  SUBCASE("frictionless") {
    const Packing p = cubic_lattice(4, 0.0, keep);
    REQUIRE(p.size() == 61);
    const StateReport r = analyze_state(p, 0.0);
    CHECK(r.touching == 192 - 18);
    CHECK(r.rattlers == 1);
    CHECK(r.contacts == 192 - 18 - 3);
    CHECK(r.x0 == granpack::test::approx(1.0 / 61.0));
    CHECK(r.z == granpack::test::approx(342.0 / 61.0));
    CHECK(r.z_star == granpack::test::approx(342.0 / 60.0));
    const Backbone b = find_backbone(p, compute_static_forces(p));
    CHECK(b.is_rattler[origin] == 1);
  }
  SUBCASE("frictional") {
    const Packing p = cubic_lattice(4, 0.3, keep);
    const StateReport r = analyze_state(p, 0.0);
    CHECK(r.rattlers == 0);
    CHECK(r.contacts == 174);
    CHECK(r.z == granpack::test::approx(348.0 / 61.0));
    CHECK(r.z_star == granpack::test::approx(348.0 / 61.0));
    CHECK(r.x0 == 0.0);
  }
}

TEST_CASE("analysis: elimination cascades along a dangling chain") {
  // 7^3 lattice, mu = 0.3 (k_min = 2). A 5 x 3 x 3 cavity (x = 1..5, y, z = 1..3) is
  // emptied except a chain along its axis, x = 1..4 at y = z = 2, hooked to the backbone
  // grain (0,2,2) and free at x = 4. Only the free end starts below k_min; removing it
  // drops its neighbour to one contact, and so on: all 4 chain grains go, one per pass.
  // Lattice contacts: 3 x 343 = 1029; those touching the box: 96 inside + 78 across its
  // faces = 174; left: 855 between backbone grains, plus 4 chain contacts.
  auto in_cavity = [](int x, int y, int z) {
    return x >= 1 && x <= 5 && y >= 1 && y <= 3 && z >= 1 && z <= 3;
  };
  auto in_chain = [](int x, int y, int z) { return x >= 1 && x <= 4 && y == 2 && z == 2; };
  const Packing p = cubic_lattice(
      7, 0.3, [&](int x, int y, int z) { return !in_cavity(x, y, z) || in_chain(x, y, z); });
  REQUIRE(p.size() == 343 - 45 + 4);
  const ContactForces f = compute_static_forces(p);
  CHECK(f.size() == 855 + 4);

  const Backbone b = find_backbone(p, f);
  CHECK(b.min_contacts == 2);
  CHECK(b.n_rattlers == 4);
  CHECK(b.n_contacts == 855);
  for (int k = 0; k < p.size(); ++k) {
    const Vec3 s = p.position[k] / kSpacing;
    const bool chain =
        in_chain(static_cast<int>(s[0]), static_cast<int>(s[1]), static_cast<int>(s[2]));
    CHECK(b.is_rattler[k] == (chain ? 1 : 0));
  }
  for (std::size_t c = 0; c < f.size(); ++c)
    CHECK(b.contact_active[c] == (b.is_rattler[f.i[c]] || b.is_rattler[f.j[c]] ? 0 : 1));
  CHECK(b.rattler_fraction() == granpack::test::approx(4.0 / 302.0));
  CHECK(b.coordination() == granpack::test::approx(1710.0 / 302.0));
  CHECK(b.backbone_coordination() == granpack::test::approx(1710.0 / 298.0));

  SUBCASE("with k_min = 1 the chain stays") {
    BackboneOptions o;
    o.min_contacts = 1;
    const Backbone b1 = find_backbone(p, f, o);
    CHECK(b1.n_rattlers == 0);
    CHECK(b1.n_contacts == 859);
  }
  SUBCASE("frictionless, k_min = 4: the chain goes and nothing else") {
    const Backbone b0 = find_backbone(f, p.size(), 0.0);
    CHECK(b0.min_contacts == 4);
    CHECK(b0.n_rattlers == 4);
    CHECK(b0.n_contacts == 855);
  }
}

TEST_CASE("analysis: contacts below the force threshold carry no force") {
  const Packing p = cubic_lattice(3, 0.0);
  ContactForces f = compute_static_forces(p);
  // Three of grain 0's six contacts made 1e-6 <N>: below the default 1e-4 <N> threshold.
  int weakened = 0;
  for (std::size_t c = 0; c < f.size() && weakened < 3; ++c)
    if (f.i[c] == 0 || f.j[c] == 0) {
      f.normal_force[c] *= 1e-6;
      ++weakened;
    }
  REQUIRE(weakened == 3);
  const Backbone b = find_backbone(p, f);
  CHECK(b.force_threshold > 0.0);
  CHECK(b.n_rattlers == 1);
  CHECK(b.is_rattler[0] == 1);
  CHECK(b.n_contacts == 81 - 6);

  BackboneOptions all;
  all.relative_threshold = 0.0;
  const Backbone b_all = find_backbone(p, f, all);
  CHECK(b_all.n_rattlers == 0);
  CHECK(b_all.n_contacts == 81);
}

TEST_CASE("analysis: k_min option, up to every grain a rattler") {
  const Packing p = cubic_lattice(3, 0.0);
  const ContactForces f = compute_static_forces(p);
  BackboneOptions o;
  o.min_contacts = 6;
  CHECK(find_backbone(p, f, o).n_rattlers == 0);
  o.min_contacts = 7;
  const Backbone b = find_backbone(p, f, o);
  CHECK(b.n_rattlers == 27);
  CHECK(b.n_contacts == 0);
  CHECK(b.rattler_fraction() == 1.0);
  CHECK(b.coordination() == 0.0);
  CHECK(b.backbone_coordination() == 0.0);
  const ForceStatistics s = force_statistics(f, b);
  CHECK(s.n_contacts == 0);
  CHECK(s.Z2 == 0.0);
}

TEST_CASE("analysis: force statistics by hand") {
  // N = 1, 1, 3, 3 (<N> = 2), |T|/N = 0.1, 0.3 (weak), 0.2, 0.3 (strong); one more row
  // switched off, with |T|/N = 1, must not count.
  ContactForces f;
  const double normal[] = {1.0, 1.0, 3.0, 3.0, 0.5};
  const double tangential[] = {0.1, 0.3, 0.6, 0.9, 0.5};
  for (int c = 0; c < 5; ++c) {
    f.i.push_back(c);
    f.j.push_back(c + 1);
    f.branch.push_back(Vec3(kDiameter, 0, 0));
    f.normal.push_back(Vec3(1, 0, 0));
    f.overlap.push_back(kOverlap);
    f.normal_force.push_back(normal[c]);
    f.tangential.push_back(Vec3(0, 0.6 * tangential[c], -0.8 * tangential[c]));
  }
  Backbone b;
  b.is_rattler.assign(6, 0);
  b.contact_active = {1, 1, 1, 1, 0};
  const ForceStatistics s = force_statistics(f, b);
  CHECK(s.n_contacts == 4);
  CHECK(s.n_strong == 2);
  CHECK(s.n_weak == 2);
  CHECK(s.mean_normal == granpack::test::approx(2.0));
  CHECK(s.Z2 == granpack::test::approx(20.0 / 4.0 / 4.0));  // <N^2> = 5, <N>^2 = 4
  CHECK(s.M1 == granpack::test::approx(0.25));
  CHECK(s.M2 == granpack::test::approx(0.2));

  b.contact_active.pop_back();
  CHECK_THROWS_AS(force_statistics(f, b), InputError);
}

TEST_CASE("analysis: options are validated") {
  BackboneOptions o;
  o.relative_threshold = -1e-3;
  CHECK_THROWS_WITH_AS(o.validate(), doctest::Contains("force_threshold"), InputError);
  o = BackboneOptions{};
  o.min_contacts = -1;
  CHECK_THROWS_WITH_AS(o.validate(), doctest::Contains("min_contacts"), InputError);
  AnalysisOptions a;
  a.criteria.tol_force = 0.0;
  CHECK_THROWS_AS(a.validate(), InputError);
  const Packing p = cubic_lattice(3, 0.0);
  CHECK_THROWS_AS(analyze_state(p, NAN), InputError);
  ContactForces bad = compute_static_forces(p);
  bad.j[0] = 99;
  CHECK_THROWS_AS(find_backbone(p, bad), InputError);
}

TEST_CASE("analysis: JSON report has exactly the listed keys") {
  const Packing p = cubic_lattice(3, 0.3);
  const nlohmann::json j = to_json(analyze_state(p, 0.0));
  const std::set<std::string> expected = {"n",
                                          "pressure",
                                          "stress",
                                          "kappa",
                                          "phi",
                                          "z",
                                          "z_star",
                                          "x0",
                                          "contacts",
                                          "touching",
                                          "Z2",
                                          "M1",
                                          "M2",
                                          "max_force_residual",
                                          "max_moment_residual",
                                          "stress_error",
                                          "kinetic_energy",
                                          "equilibrium",
                                          "p_max",
                                          "tau_max",
                                          "max_overlap"};
  std::set<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.insert(it.key());
  CHECK(keys == expected);
  CHECK(j["n"].is_number_integer());
  CHECK(j["n"] == 27);
  CHECK(j["contacts"] == 81);
  CHECK(j["touching"] == 81);
  REQUIRE(j["stress"].is_array());
  CHECK(j["stress"].size() == 3);
  CHECK(j["equilibrium"].is_boolean());
  CHECK(j["equilibrium"] == true);
  CHECK(j["z_star"].get<double>() == granpack::test::approx(6.0));
  CHECK(j["pressure"].get<double>() == granpack::test::approx(j["stress"][0].get<double>()));
}

TEST_CASE("analysis: reference pressure of the criteria, and solver residuals") {
  Packing p = cubic_lattice(3, 0.0);
  const double sigma = analyze_state(p, 0.0).pressure;

  SUBCASE("given target") {
    const StateReport r = analyze_state(p, 2.0 * sigma);
    CHECK(r.reference_pressure == 2.0 * sigma);
    CHECK(r.equilibrium.stress_error == granpack::test::approx(0.5));
    CHECK_FALSE(r.equilibrium.equilibrium);
  }
  SUBCASE("packing.pressure when the target is <= 0") {
    p.pressure = 2.0 * sigma;
    const StateReport r = analyze_state(p, -1.0);
    CHECK(r.reference_pressure == 2.0 * sigma);
    CHECK(r.equilibrium.stress_error == granpack::test::approx(0.5));
  }
  SUBCASE("mean stress when both are 0") {
    const StateReport r = analyze_state(p, 0.0);
    CHECK(r.reference_pressure == granpack::test::approx(sigma).epsilon(1e-15));
    CHECK(r.equilibrium.stress_error < 1e-12);
  }
  SUBCASE("no stress at all: residuals undefined, null in JSON") {
    Packing gas = cubic_lattice(3, 0.0);
    for (double& radius : gas.radius) radius = 0.4 * kDiameter;
    const StateReport r = analyze_state(gas, 0.0);
    CHECK(r.touching == 0);
    CHECK(r.rattlers == 27);
    CHECK(r.pressure == 0.0);
    CHECK(std::isinf(r.kappa));
    CHECK(std::isnan(r.equilibrium.max_force_residual));
    CHECK_FALSE(r.equilibrium.equilibrium);
    const nlohmann::json j = to_json(r);
    CHECK(j["max_force_residual"].is_null());
    CHECK(j["kappa"].is_null());
    CHECK(j["x0"] == 1.0);
  }
  SUBCASE("solver's own residuals override") {
    EquilibriumReport solver;
    solver.max_force_residual = 3e-5;
    solver.max_moment_residual = 2e-5;
    solver.stress_error = 1e-5;
    solver.kinetic_energy = 4e-9;
    solver.equilibrium = true;
    const StateReport r = analyze_state(p, 2.0 * sigma, AnalysisOptions{}, &solver);
    CHECK(r.residuals_from_solver);
    CHECK(r.equilibrium.max_force_residual == 3e-5);
    CHECK(r.equilibrium.stress_error == 1e-5);
    CHECK(r.equilibrium.equilibrium);
    const nlohmann::json j = to_json(r);
    CHECK(j["max_moment_residual"].get<double>() == 2e-5);
    CHECK(j["kinetic_energy"].get<double>() == 4e-9);
    CHECK(format_report(r).find("solver") != std::string::npos);
  }
}

TEST_CASE("analysis: text summary names every quantity") {
  const Packing p = cubic_lattice(3, 0.3);
  const std::string text = format_report(analyze_state(p, 0.0));
  for (const char* word : {"Phi", "kappa", "z*", "x0", "Z(2)", "M1", "M2", "rattlers", "max force",
                           "max moment", "stress error", "kinetic energy", "equilibrium"})
    CHECK_MESSAGE(text.find(word) != std::string::npos, word);
  CHECK(text.back() == '\n');
  CHECK(std::count(text.begin(), text.end(), '\n') >= 10);
}

TEST_CASE("equilibrium: strict is the default, and the mode's names round-trip") {
  CHECK(EquilibriumCriteria{}.mode == CriteriaMode::Strict);
  for (CriteriaMode m : {CriteriaMode::Strict, CriteriaMode::Paper})
    CHECK(criteria_mode_from_string(to_string(m)) == m);
  CHECK(to_string(CriteriaMode::Paper) == "paper");
  CHECK_THROWS_WITH_AS(criteria_mode_from_string("literal"),
                       doctest::Contains("strict, paper"), InputError);
}

// Two grains at rest in a cubic cell; the loads are set by hand (a dynamic state's, as the
// DEM hands them to the test), the stress exactly P on every axis.
TEST_CASE("equilibrium: strict and paper give different verdicts on the same state") {
  Packing p;
  add_grain(p, Vec3::Constant(0.25 * kDiameter), 0.5 * kDiameter);
  add_grain(p, Vec3::Constant(0.75 * kDiameter), 0.5 * kDiameter);
  p.cell.length = Vec3::Constant(2.0 * kDiameter);
  const double P = 1e4, unit = P * kDiameter * kDiameter;  // P a^2, N
  const Mat3 stress = P * Mat3::Identity();
  const std::vector<Vec3> none(2, Vec3::Zero());
  EquilibriumCriteria strict, paper;
  paper.mode = CriteriaMode::Paper;

  SUBCASE("viscous forces balancing an elastic imbalance: only the paper's passes") {
    // Elastic force 1e-2 P a^2 on grain 0 (100 eps_F), cancelled by its viscous force
    // N^v = zeta sqrt(2 m K_N) hdot of a contact still closing: the total is 0.
    const std::vector<Vec3> elastic = {Vec3(1e-2 * unit, 0, 0), Vec3(-1e-2 * unit, 0, 0)};
    const DynamicLoads loads{elastic, none, none, stress, stress};
    const EquilibriumReport s = check_equilibrium(p, loads, P, strict);
    const EquilibriumReport q = check_equilibrium(p, loads, P, paper);
    CHECK(s.max_force_residual == granpack::test::approx(1e-2));
    CHECK_FALSE(s.equilibrium);
    CHECK(q.max_force_residual == 0.0);
    CHECK(q.equilibrium);
  }
  SUBCASE("the viscous share of the stress: judged by the paper's only") {
    // The cell still contracts: the contacts' viscous forces carry 1e-3 P of the stress.
    const Mat3 elastic_stress = (1.0 - 1e-3) * stress;
    const DynamicLoads loads{none, none, none, elastic_stress, stress};
    CHECK(check_equilibrium(p, loads, P, strict).stress_error == granpack::test::approx(1e-3));
    CHECK_FALSE(check_equilibrium(p, loads, P, strict).equilibrium);
    CHECK(check_equilibrium(p, loads, P, paper).equilibrium);
  }
  SUBCASE("a uniform affine velocity: kinetic energy for strict only") {
    // Grains at rest in the cell frame, the cell straining at eps_dot: the affine kinetic
    // energy per grain is m eps_dot^2 L^2 / 8 (three axes of 1/12 each, halved).
    const double eps_dot = 1e-2 * std::sqrt(P / (p.mean_mass() / kDiameter));
    p.cell.strain_rate = Vec3::Constant(eps_dot);
    const DynamicLoads loads{none, none, none, stress, stress};
    const EquilibriumReport s = check_equilibrium(p, loads, P, strict);
    const double L = p.cell.length[0];
    CHECK(s.kinetic_energy ==
          granpack::test::approx(p.mean_mass() * eps_dot * eps_dot * L * L / 8.0 /
                                 (unit * kDiameter)).epsilon(1e-12));
    CHECK_FALSE(s.equilibrium);
    const EquilibriumReport q = check_equilibrium(p, loads, P, paper);
    CHECK(q.kinetic_energy == 0.0);
    CHECK(q.equilibrium);
  }
  SUBCASE("strict on the dynamic loads is the static test on the elastic ones, bit for bit") {
    const std::vector<Vec3> elastic = {Vec3(3e-5 * unit, -2e-5 * unit, 0), Vec3(0, 1e-5 * unit, 0)};
    const std::vector<Vec3> total = {Vec3(9e-5 * unit, 0, 0), Vec3::Zero()};
    const std::vector<Vec3> moment = {Vec3(0, 0, 2e-5 * unit * kDiameter), Vec3::Zero()};
    const Mat3 total_stress = 1.01 * stress;
    const DynamicLoads loads{elastic, total, moment, stress, total_stress};
    const EquilibriumReport d = check_equilibrium(p, loads, P, strict);
    const EquilibriumReport e = check_equilibrium(p, elastic, moment, stress, P, strict);
    CHECK(d.max_force_residual == e.max_force_residual);
    CHECK(d.max_moment_residual == e.max_moment_residual);
    CHECK(d.stress_error == e.stress_error);
    CHECK(d.kinetic_energy == e.kinetic_energy);
    CHECK(d.equilibrium == e.equilibrium);
  }
}
