// The DEM's tangential pass over contact arrays against the one-contact kernel it restates.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "contact/hertz_mindlin.hpp"
#include "contact/tangential_pass.hpp"

using namespace granpack;

namespace {

// One contact's inputs, drawn to visit every branch of tangential_step.
struct Contact {
  Vec3 n, n_old, t_old, v;
  double h, h_old, twist_rate;
};

Vec3 unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return Vec3(g(rng), g(rng), g(rng)).normalized();
}

// Contact q of a sample of glass beads of radius 0.5 mm, dt = 1e-6 s: overlaps ~1e-7 m,
// the normal turned by up to 0.1 rad, T up to mu N of the old overlap (off the old plane for
// q % 13 == 5), speeds from 1e-4 to 1 m/s (stick and slip), q % 7 == 3 new contacts,
// q % 11 == 4 with T = 0, q % 9 == 2 without twist, q % 17 == 6 with a twist of 2e-3 rad.
Contact draw(std::mt19937_64& rng, int q, const PairParams& law) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Contact c;
  c.n_old = unit(rng);
  const double turn = q % 5 == 0 ? 0.1 * u(rng) : 1e-4 * u(rng);
  c.n = Eigen::AngleAxisd(turn, unit(rng)) * c.n_old;
  c.h_old = q % 7 == 3 ? 0.0 : 1e-7 * (0.5 + u(rng));
  c.h = 1e-7 * (0.5 + u(rng));
  const Vec3 e = unit(rng);
  Vec3 t = q % 13 == 5 ? e : Vec3(e - c.n_old * c.n_old.dot(e));
  const double limit = law.friction * hertz_normal_force(law.modulus, law.eff_radius, c.h_old);
  c.t_old = q % 11 == 4 ? Vec3(Vec3::Zero()) : Vec3(t.normalized() * limit * u(rng));
  c.v = unit(rng) * std::pow(10.0, -4.0 + 4.0 * u(rng));
  c.twist_rate = q % 9 == 2 ? 0.0 : q % 17 == 6 ? 2e3 : 1e-1 * (u(rng) - 0.5);
  return c;
}

}  // namespace

TEST_CASE("contact: the tangential pass over arrays gives tangential_step's T to the bit") {
  // The pass evaluates tangential_step's formulas without branches (both sides of each test,
  // one selected) and redoes the rare contacts that take another formula: every T must be
  // the kernel's to the bit (an exact zero may differ in sign, which == ignores), in every
  // branch: new contact, T = 0, loading and unloading, stick and slip, a turn of the normal
  // below and above the series' 1e-5 in 1 - cos, no twist, and the redone cases (a twist of
  // 1e-3 rad or more, a T off the tangent plane).
  const double dt = 1e-6, radius = 5e-4;
  const PairParams law = PairParams::make(Material{}, radius, radius, 1.3e-6, 1.3e-6);
  const int count = 400, begin = 3;  // an offset start, as a thread's block has
  std::mt19937_64 rng(26);
  std::vector<Contact> cs;
  for (int q = 0; q < count; ++q) cs.push_back(draw(rng, q, law));
  const std::size_t m = begin + count;
  std::vector<double> nx(m), ny(m), nz(m), h(m), kn(m), nf(m), rs(m, law.eff_radius), vx(m),
      vy(m), vz(m), w(m), ux(m), uy(m), uz(m), ox(m), oy(m), oz(m), h_old(m), tx(m), ty(m),
      tz(m), vn(m), redo(m);
  for (int q = 0; q < count; ++q) {
    const Contact& c = cs[q];
    const std::size_t i = begin + q;
    nx[i] = c.n[0], ny[i] = c.n[1], nz[i] = c.n[2], h[i] = c.h;
    kn[i] = hertz_normal_stiffness(law.modulus, law.eff_radius, c.h);
    nf[i] = hertz_normal_force(law.modulus, law.eff_radius, c.h);
    vx[i] = c.v[0], vy[i] = c.v[1], vz[i] = c.v[2], w[i] = c.twist_rate;
    ux[i] = c.t_old[0], uy[i] = c.t_old[1], uz[i] = c.t_old[2];
    ox[i] = c.n_old[0], oy[i] = c.n_old[1], oz[i] = c.n_old[2], h_old[i] = c.h_old;
  }
  const TangentialArrays a{nx.data(), ny.data(), nz.data(), h.data(), kn.data(), nf.data(),
                           rs.data(), vx.data(), vy.data(), vz.data(), w.data(), ux.data(),
                           uy.data(), uz.data(), ox.data(), oy.data(), oz.data(), h_old.data(),
                           tx.data(), ty.data(), tz.data(), vn.data(), redo.data()};
  const std::size_t redone = tangential_pass(law, dt, a, begin, count);
  int slid = 0, unloaded = 0, fresh = 0;
  for (int q = 0; q < count; ++q) {
    CAPTURE(q);
    const Contact& c = cs[q];
    const std::size_t i = begin + q;
    Vec3 t = c.t_old, n_old = c.n_old;
    double hh = c.h_old;
    const ContactKinematics k{c.n, c.h, c.v, c.twist_rate};
    const ContactResponse r = hertz_mindlin_step(law, k, dt, t, n_old, hh);
    CHECK(tx[i] == t[0]);
    CHECK(ty[i] == t[1]);
    CHECK(tz[i] == t[2]);
    CHECK(vn[i] == c.v.dot(c.n));
    slid += r.sliding;
    unloaded += c.h < c.h_old;
    fresh += c.h_old == 0.0;
  }
  // The sample visits the branches it is meant to.
  CHECK(redone >= 30);  // 39 of the sample
  CHECK(redone < count / 4);
  CHECK(slid > count / 10);
  CHECK(slid < count - count / 10);
  CHECK(unloaded > count / 5);
  CHECK(fresh > count / 10);
}
