// Double-double positions (model/fine_position.hpp): the error-free sums they rest on,
// checked against quadruple precision (GCC's __float128, 113-bit mantissa).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>

#include "model/fine_position.hpp"
#include "model/packing.hpp"

using namespace granpack;

namespace {
using Quad = __float128;
double ulp(double x) { return std::nextafter(std::fabs(x), INFINITY) - std::fabs(x); }
}  // namespace

TEST_CASE("fine positions: two_sum is exact and add keeps what a double drops") {
  double s, e;
  fine::two_sum(1.0, 1e-17, s, e);
  CHECK(s == 1.0);
  CHECK(e == 1e-17);
  // 10^6 moves of 1e-20 m onto x = 0.01 m: a double does not move (ulp 1.7e-18), the
  // double-double position moves by 1e-14 m.
  double x = 0.01, hi = 0.01, lo = 0.0;
  for (int k = 0; k < 1000000; ++k) {
    x += 1e-20;
    fine::add(hi, lo, 1e-20);
  }
  CHECK(x == 0.01);
  const Quad moved = (static_cast<Quad>(hi) + lo) - Quad(0.01);
  CHECK(std::fabs(static_cast<double>(moved) - 1e-14) < 1e-22);
  CHECK(std::fabs(lo) <= 0.5 * ulp(hi));
}

TEST_CASE("fine positions: a separation across the periodic boundary keeps the sub-ulp parts") {
  Packing p;
  p.resize(2);
  p.cell.length = Vec3(0.016, 0.0161, 0.0159);
  p.position[0] = Vec3(0.0159995, 0.008, 1e-7);
  p.position[1] = Vec3(0.0004995, 0.0080009, 0.0158999);
  p.position_fine = {Vec3(1.3e-19, -4e-20, 2e-24), Vec3(-7e-19, 6e-19, 1.1e-18)};
  const Vec3 r = p.separation(0, 1);
  const Vec3 plain = p.cell.minimum_image(p.position[1] - p.position[0]);
  for (int a = 0; a < 3; ++a) {
    CAPTURE(a);
    const Quad L = p.cell.length[a];
    Quad exact = static_cast<Quad>(p.position[1][a]) - p.position[0][a];
    exact -= L * std::nearbyint(static_cast<double>(exact / L));
    exact += static_cast<Quad>(p.position_fine[1][a]) - p.position_fine[0][a];
    CHECK(std::fabs(static_cast<double>(r[a] - exact)) <= ulp(r[a]));
    CHECK(std::fabs(plain[a] - r[a]) > 0.0);  // the plain difference loses the fine parts
  }
  // The sub-ulp part of the cell length enters the pairs across the boundary (axes 0, 2).
  p.cell.length_fine = Vec3(3e-19, 0.0, -1e-18);
  const Vec3 rl = p.separation(0, 1);
  CHECK(std::fabs((rl[0] - r[0]) - 3e-19) <= ulp(r[0]));
  CHECK(rl[1] == r[1]);
  CHECK(std::fabs((rl[2] - r[2]) - 1e-18) <= ulp(r[2]));
  p.cell.length_fine.setZero();
  // Without fine parts the separation is still computed with error ulp(|r|), not ulp(L).
  p.position_fine.clear();
  const Vec3 r0 = p.separation(0, 1);
  for (int a = 0; a < 3; ++a) {
    const Quad L = p.cell.length[a];
    Quad exact = static_cast<Quad>(p.position[1][a]) - p.position[0][a];
    exact -= L * std::nearbyint(static_cast<double>(exact / L));
    CHECK(std::fabs(static_cast<double>(r0[a] - exact)) <= 0.5 * ulp(r0[a]));
  }
}

TEST_CASE("fine positions: wrap folds into the cell and moves the rounding into the low part") {
  const Vec3 L(0.016, 0.016, 0.016);
  Vec3 hi(-1e-21, 0.016 + 3e-9, 0.0321), lo(0.0, 1e-20, -2e-19);
  const Quad before[3] = {static_cast<Quad>(hi[0]) + lo[0],
                                 static_cast<Quad>(hi[1]) + lo[1],
                                 static_cast<Quad>(hi[2]) + lo[2]};
  fine::wrap(hi, lo, L, Vec3::Zero());
  // Axis 0 stays at -1e-21 (= L - 1e-21 on the torus) with hi = 0; axes 1, 2 fold by -L, -2L.
  const Quad shift[3] = {Quad(0), -static_cast<Quad>(L[1]), -Quad(2) * L[2]};
  for (int a = 0; a < 3; ++a) {
    CAPTURE(a);
    CHECK(hi[a] >= 0.0);
    CHECK(hi[a] < L[a]);
    const Quad after = static_cast<Quad>(hi[a]) + lo[a];
    CHECK(std::fabs(static_cast<double>(after - (before[a] + shift[a]))) < 1e-21);
  }
  // -1e-21 + L rounds to L: hi is 0 and the (negative) remainder is kept in lo.
  CHECK(hi[0] == 0.0);
  CHECK(lo[0] == -1e-21);
}

TEST_CASE("fine positions: the affine map of a strain is applied to double-double accuracy") {
  Vec3 hi(0.0123456789, 0.001, 0.0159), lo(1e-19, 0.0, -3e-20);
  const Vec3 e(1e-9, -3e-12, 2.5e-5);
  Quad exact[3];
  for (int a = 0; a < 3; ++a) exact[a] = (static_cast<Quad>(hi[a]) + lo[a]) * (Quad(1) + e[a]);
  fine::scale(hi, lo, e);
  for (int a = 0; a < 3; ++a) {
    CAPTURE(a);
    CHECK(std::fabs(static_cast<double>((hi[a] + static_cast<Quad>(lo[a])) - exact[a])) <
          1e-22);
  }
}

TEST_CASE("fine positions: the overlap of a near-touching pair is known to ~ulp(h), across the boundary too") {
  // h ~ 1e-5 a: h = R_i + R_j - |r| cancels two numbers of 1e-3 m to 1e-8 m. The reference
  // in quadruple precision from the same double-double positions and cell.
  Packing p;
  p.resize(2);
  p.cell.length = Vec3(0.016, 0.0161, 0.0159);
  p.cell.length_fine = Vec3(1.1e-18, 0.0, -7e-19);
  p.radius = {5e-4, 5.1e-4};
  const double d = 1.01e-3 - 1e-8;  // |r| for h = 1e-8 m
  const Vec3 dir = Vec3(0.6, 0.48, 0.64).normalized();
  p.position[0] = Vec3(0.0157, 0.008, 0.0003);
  p.position_fine = {Vec3(2e-19, -1e-19, 3e-20), Vec3::Zero()};
  p.position[1] = p.cell.wrap(p.position[0] + d * dir);  // across the x boundary
  p.position_fine[1] = Vec3(-4e-19, 1.5e-19, 0.0);
  Vec3 r;
  const double h = p.overlap(0, 1, r);
  Quad q2 = 0;
  for (int a = 0; a < 3; ++a) {
    const Quad L = static_cast<Quad>(p.cell.length[a]) + p.cell.length_fine[a];
    Quad x = static_cast<Quad>(p.position[1][a]) - p.position[0][a];
    x -= L * std::nearbyint(static_cast<double>(x / L));
    x += static_cast<Quad>(p.position_fine[1][a]) - p.position_fine[0][a];
    q2 += x * x;
  }
  // sqrt by Newton's iteration in Quad from the double estimate.
  Quad qd = std::sqrt(static_cast<double>(q2));
  for (int it = 0; it < 3; ++it) qd = 0.5 * (qd + q2 / qd);
  const Quad exact_h = (static_cast<Quad>(p.radius[0]) + p.radius[1]) - qd;
  CAPTURE(h);
  CHECK(h > 0.0);
  CHECK(std::fabs(static_cast<double>(h - exact_h)) <= 4.0 * ulp(h));
  // The plain difference of doubles is off by ~ulp(2R) / h ~ 1e-11 relative, 1e4 ulp(h).
  const double plain = p.radius[0] + p.radius[1] - p.cell.minimum_image(p.position[1] - p.position[0]).norm();
  CHECK(std::fabs(static_cast<double>(plain - exact_h)) > 100.0 * ulp(h));
}

TEST_CASE("fine positions: wrap uses the sub-ulp part of the cell length") {
  const Vec3 L(0.016, 0.016, 0.016), L_lo(2e-18, -3e-18, 0.0);
  Vec3 hi(0.0165, -0.0004, 0.005), lo(1e-19, -2e-19, 0.0);
  const Quad before[3] = {static_cast<Quad>(hi[0]) + lo[0], static_cast<Quad>(hi[1]) + lo[1],
                          static_cast<Quad>(hi[2]) + lo[2]};
  fine::wrap(hi, lo, L, L_lo);
  const Quad full[3] = {static_cast<Quad>(L[0]) + L_lo[0], static_cast<Quad>(L[1]) + L_lo[1],
                        static_cast<Quad>(L[2]) + L_lo[2]};
  const Quad expect[3] = {before[0] - full[0], before[1] + full[1], before[2]};
  for (int a = 0; a < 3; ++a) {
    CAPTURE(a);
    CHECK(hi[a] >= 0.0);
    CHECK(hi[a] < L[a]);
    CHECK(std::fabs(static_cast<double>((static_cast<Quad>(hi[a]) + lo[a]) - expect[a])) < 1e-21);
  }
}

TEST_CASE("nearest_integer is std::nearbyint for |x| < 2^51 (the minimum image's rounding)") {
  auto same = [](double x) {
    const double a = nearest_integer(x), b = std::nearbyint(x);
    CAPTURE(x);
    CHECK((a == b || (std::isnan(a) && std::isnan(b))));
    if (a != 0.0) CHECK(std::signbit(a) == std::signbit(b));  // zeros: +0 (see vec.hpp)
  };
  // Ties go to even; the ends of the range; NaN and infinities pass through.
  for (double x : {0.0, -0.0, 0.5, -0.5, 1.5, -1.5, 2.5, -2.5, 0.49999999999999994, -0.4,
                   1e-300, -1e-300, 3.0, 2251799813685247.5, -2251799813685247.5,
                   2251799813685246.5, double(INFINITY), -double(INFINITY), double(NAN)})
    same(x);
  // Separations over a cell length: |x| of order 1, where the minimum image calls it.
  std::uint64_t state = 12345;
  for (int k = 0; k < 100000; ++k) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    const double u = static_cast<double>(state >> 11) * 0x1.0p-53;  // [0, 1)
    same(4.0 * u - 2.0);
    same((u - 0.5) * 1e6);
  }
  CHECK(Cell{Vec3(2.0, 3.0, 4.0)}.minimum_image(Vec3(1.5, -1.6, 2.0)).isApprox(Vec3(-0.5, 1.4, 2.0)));
}
