#include "analysis/bond_order.hpp"

#include <gsl/gsl_sf_legendre.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <string>

#include "contact/neighbor_list.hpp"
#include "model/errors.hpp"

namespace granpack {

namespace {

constexpr int kLmax = 6;

// Y_lm(u), m = 0..l, for l = 4 and 6 (the m < 0 terms are (-1)^m conj(Y_lm): every sum
// below over m = -l..l is the m = 0 term plus twice the real part of the m > 0 terms).
struct Harmonics {
  std::array<std::complex<double>, 5> y4;
  std::array<std::complex<double>, 7> y6;
};

class HarmonicsOf {
 public:
  HarmonicsOf() : plm_(gsl_sf_legendre_array_n(kLmax)) {}
  // u: unit vector. Y_lm(theta, phi) = sphPlm(l, m, cos theta) e^{i m phi}, sphPlm the
  // orthonormalised associated Legendre function (GSL_SF_LEGENDRE_SPHARM) with the
  // Condon-Shortley phase. cos theta is clamped to [-1, 1], where GSL cannot fail.
  void operator()(const Vec3& u, Harmonics& h) {
    const double x = std::clamp(u.z(), -1.0, 1.0);
    gsl_sf_legendre_array_e(GSL_SF_LEGENDRE_SPHARM, kLmax, x, -1.0, plm_.data());
    const double rho = std::hypot(u.x(), u.y());
    // e^{i phi}; a bond along z has no azimuth (its m > 0 terms vanish with sin theta).
    const std::complex<double> e = rho > 0.0 ? std::complex<double>(u.x() / rho, u.y() / rho) : 1.0;
    std::complex<double> em = 1.0;
    for (int m = 0; m <= kLmax; ++m) {
      if (m <= 4) h.y4[m] = plm_[gsl_sf_legendre_array_index(4, m)] * em;
      h.y6[m] = plm_[gsl_sf_legendre_array_index(6, m)] * em;
      em *= e;
    }
  }

 private:
  std::vector<double> plm_;
};

// sum_{m=-l..l} a_lm b_lm* from the m >= 0 terms.
template <std::size_t K>
double sum_m(const std::array<std::complex<double>, K>& a,
             const std::array<std::complex<double>, K>& b) {
  double s = (a[0] * std::conj(b[0])).real();
  for (std::size_t m = 1; m < K; ++m) s += 2.0 * (a[m] * std::conj(b[m])).real();
  return s;
}

// q_l from sum_m |q_lm|^2: sqrt(4 pi / (2l + 1) S).
double order_parameter(int l, double sum_squares) {
  return std::sqrt(4.0 * M_PI / (2.0 * l + 1.0) * std::max(0.0, sum_squares));
}

}  // namespace

void BondOrderOptions::validate() const {
  check_fields(*this, "BondOrderOptions");
}

BondOrder bond_order(const Packing& p, const BondOrderOptions& options) {
  options.validate();
  const int n = p.size();
  if (n < 2) throw InputError("bond_order: " + std::to_string(n) + " grains: need at least 2");
  const double a = p.mean_diameter();
  const double r_cut = options.r_cut * a;  // m
  const double half_box = 0.5 * p.cell.length.minCoeff();
  if (!(r_cut < half_box))
    throw InputError("bond order: the cutoff (--bond-rcut) " + format_number(options.r_cut, 4) +
                     " a must be < half the shortest cell length, " +
                     format_number(half_box / a, 4) +
                     " a: use a smaller cutoff or a larger packing");

  BondOrder out;
  out.r_cut = options.r_cut;
  const double r_min = *std::min_element(p.radius.begin(), p.radius.end());
  NeighborList list;
  list.build(p.position, p.radius, p.cell, std::max(0.0, r_cut - 2.0 * r_min));

  // Bonds and their harmonics; local and global sums.
  std::vector<int> bi, bj;
  std::vector<Harmonics> local(n);
  for (Harmonics& h : local) h.y4.fill(0.0), h.y6.fill(0.0);
  Harmonics global, y;
  global.y4.fill(0.0);
  global.y6.fill(0.0);
  out.neighbors.assign(n, 0);
  HarmonicsOf harmonics;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const int i = list.first()[k], j = list.second()[k];
    const Vec3 r = p.cell.minimum_image(p.position[j] - p.position[i]);
    const double d = r.norm();
    if (!(d < r_cut) || d == 0.0) continue;
    harmonics(r / d, y);
    for (Harmonics* h : {&local[i], &local[j], &global}) {  // l even: Y_lm(-u) = Y_lm(u)
      for (int m = 0; m < 5; ++m) h->y4[m] += y.y4[m];
      for (int m = 0; m < 7; ++m) h->y6[m] += y.y6[m];
    }
    ++out.neighbors[i];
    ++out.neighbors[j];
    bi.push_back(i);
    bj.push_back(j);
  }
  out.bonds = static_cast<long>(bi.size());
  out.mean_neighbors = 2.0 * out.bonds / n;
  if (out.bonds > 0) {
    const double inv = 1.0 / out.bonds;
    for (auto& c : global.y4) c *= inv;
    for (auto& c : global.y6) c *= inv;
    out.Q4 = order_parameter(4, sum_m(global.y4, global.y4));
    out.Q6 = order_parameter(6, sum_m(global.y6, global.y6));
  }

  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.q4.assign(n, nan);
  out.q6.assign(n, nan);
  std::vector<double> norm6(n, 0.0);  // sqrt(sum_m |q_6m(i)|^2)
  int with_bonds = 0;
  for (int i = 0; i < n; ++i) {
    if (out.neighbors[i] == 0) continue;
    const double inv = 1.0 / out.neighbors[i];
    for (auto& c : local[i].y4) c *= inv;
    for (auto& c : local[i].y6) c *= inv;
    const double s6 = sum_m(local[i].y6, local[i].y6);
    out.q4[i] = order_parameter(4, sum_m(local[i].y4, local[i].y4));
    out.q6[i] = order_parameter(6, s6);
    norm6[i] = std::sqrt(std::max(0.0, s6));
    out.mean_q4 += out.q4[i];
    out.mean_q6 += out.q6[i];
    ++with_bonds;
  }
  if (with_bonds > 0) {
    out.mean_q4 /= with_bonds;
    out.mean_q6 /= with_bonds;
  } else {
    out.mean_q4 = out.mean_q6 = nan;
  }

  out.connections.assign(n, 0);
  for (std::size_t b = 0; b < bi.size(); ++b) {
    const int i = bi[b], j = bj[b];
    const double norms = norm6[i] * norm6[j];
    if (!(norms > 0.0)) continue;
    if (sum_m(local[i].y6, local[j].y6) / norms > options.dot_threshold) {
      ++out.connections[i];
      ++out.connections[j];
    }
  }
  out.crystal.assign(n, 0);
  for (int i = 0; i < n; ++i)
    if (out.connections[i] >= options.min_connections) {
      out.crystal[i] = 1;
      ++out.crystal_like;
    }
  out.crystal_fraction = static_cast<double>(out.crystal_like) / n;
  return out;
}

}  // namespace granpack
