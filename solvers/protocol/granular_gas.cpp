#include "protocol/granular_gas.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "model/errors.hpp"
#include "protocol/random_vector.hpp"

namespace granpack {

namespace {

// Grains binned on a grid of cubes at least one largest diameter wide, for the overlap
// tests of a cubic periodic cell of side L: a grain overlaps only grains in its own and
// the 26 neighbouring bins (one bin, all grains, when the cell is under 3 diameters).
class BinGrid {
 public:
  BinGrid(double L, double dmax) : L_(L), nb_(L / dmax >= 3.0 ? static_cast<int>(L / dmax) : 1) {
    bins_.resize(static_cast<std::size_t>(nb_) * nb_ * nb_);
  }
  int bin_of(const Vec3& x) const {
    auto b = [&](double c) {
      const double f = c / L_ - std::floor(c / L_);  // fold into [0, 1)
      return std::min(nb_ - 1, static_cast<int>(f * nb_));
    };
    return (b(x[0]) * nb_ + b(x[1])) * nb_ + b(x[2]);
  }
  void insert(int k, const Vec3& x) { bins_[bin_of(x)].push_back(k); }
  void remove(int k, const Vec3& x) {
    std::vector<int>& v = bins_[bin_of(x)];
    v.erase(std::find(v.begin(), v.end(), k));
  }
  // Calls f(q) for every grain q binned within reach of x (q may be the grain at x).
  template <class F>
  void for_near(const Vec3& x, F&& f) const {
    const int id = bin_of(x), bx = id / (nb_ * nb_), by = (id / nb_) % nb_, bz = id % nb_;
    const int reach = nb_ >= 3 ? 1 : 0;
    for (int dx = -reach; dx <= reach; ++dx)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dz = -reach; dz <= reach; ++dz) {
          const int ox = (bx + dx + nb_) % nb_, oy = (by + dy + nb_) % nb_,
                    oz = (bz + dz + nb_) % nb_;
          for (int q : bins_[(static_cast<std::size_t>(ox) * nb_ + oy) * nb_ + oz]) f(q);
        }
  }

 private:
  double L_;
  int nb_;
  std::vector<std::vector<int>> bins_;
};

// min over the binned grains q != k of |x - x_q| / (R_k + R_q): the largest scale of the
// radii at which grain k at x overlaps nothing (+inf when alone).
double clearance(const Packing& p, const BinGrid& grid, int k, const Vec3& x) {
  double c = std::numeric_limits<double>::infinity();
  grid.for_near(x, [&](int q) {
    if (q == k) return;
    const double d2 = p.cell.minimum_image(p.position[q] - x).squaredNorm();
    const double rs = p.radius[k] + p.radius[q];
    c = std::min(c, d2 / (rs * rs));
  });
  return std::sqrt(c);
}

// Does grain k at x, radii scaled by s, overlap a binned grain other than k?
bool overlaps(const Packing& p, const BinGrid& grid, int k, const Vec3& x, double s) {
  bool hit = false;
  grid.for_near(x, [&](int q) {
    if (hit || q == k) return;
    const double rs = s * (p.radius[k] + p.radius[q]);
    hit = p.cell.minimum_image(p.position[q] - x).squaredNorm() < rs * rs;
  });
  return hit;
}

// Random sequential addition at radii s R_k in the cell of p (positions written).
void random_sequential_addition(Packing& p, BinGrid& grid, double s, std::mt19937_64& rng,
                                double phi, double target_phi) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double L = p.cell.length[0];
  const long max_tries = 1000L * p.size() + 100000L;
  long tries = 0;
  for (int k = 0; k < p.size(); ++k) {
    for (;;) {
      if (++tries > max_tries)
        throw InputError("granular gas: could not place grain " + std::to_string(k) +
                         " without overlap at solid fraction " + std::to_string(phi) +
                         (phi == target_phi ? std::string("; lower --phi0")
                                            : " (the start of the Monte Carlo growth to " +
                                                  std::to_string(target_phi) + "); raise --n"));
      const Vec3 x = random_vec3(uni, rng) * L;
      if (overlaps(p, grid, k, x, s)) continue;
      p.position[k] = x;
      grid.insert(k, x);
      break;
    }
  }
}

// Hard-sphere Monte Carlo with growing radii (a Lubachevsky-Stillinger compression by
// Monte Carlo moves). The radii are s R_k; each round aims at s' = s (1 + g): a random
// displacement of a grain is kept if it overlaps nothing at s and either clears every
// neighbour at s' or increases the grain's clearance (so the moves spread the pairs closer
// than s' apart); once every pair clears s', s = s' and g grows by 1.2 (it halves after
// 20 sweeps without success). The step adapts to keep 30-50 % of the moves. The growth
// ends at s = 1 + 1e-9, so that no pair overlaps at s = 1 whatever the round-off of the
// overlap tests.
void grow_by_monte_carlo(Packing& p, BinGrid& grid, double s, std::mt19937_64& rng, double phi) {
  std::uniform_real_distribution<double> uni(-0.5, 0.5);
  const int n = p.size();
  const double a = p.mean_diameter();
  double step = 0.1 * a, growth = 1e-3;
  int failed = 0;
  constexpr long kMaxSweeps = 100000;
  constexpr double kFinal = 1.0 + 1e-9;
  for (long sweep = 0; s < kFinal; ++sweep) {
    if (sweep == kMaxSweeps)
      throw InputError("granular gas: Monte Carlo growth stuck at solid fraction " +
                       std::to_string(phi * s * s * s) + " after " + std::to_string(kMaxSweeps) +
                       " sweeps (target " + std::to_string(phi) +
                       "); lower --phi0, or raise --n (a small cell jams sooner)");
    const double target = std::min(kFinal, s * (1.0 + growth));
    long accepted = 0;
    for (int k = 0; k < n; ++k) {
      const Vec3 x = p.cell.wrap(p.position[k] + step * random_vec3(uni, rng));
      const double c_new = clearance(p, grid, k, x);
      if (c_new < s) continue;
      if (c_new < target && c_new <= clearance(p, grid, k, p.position[k])) continue;
      grid.remove(k, p.position[k]);
      p.position[k] = x;
      grid.insert(k, x);
      ++accepted;
    }
    const double rate = static_cast<double>(accepted) / n;
    if (rate > 0.5) step = std::min(0.5 * a, 1.1 * step);
    if (rate < 0.3) step *= 0.9;
    double s_max = std::numeric_limits<double>::infinity();  // every pair's clearance
    for (int k = 0; k < n; ++k) s_max = std::min(s_max, clearance(p, grid, k, p.position[k]));
    if (s_max >= target) {
      s = target;
      growth *= 1.2;
      failed = 0;
    } else if (++failed == 20) {
      growth *= 0.5;
      failed = 0;
    }
  }
}

}  // namespace

void GasOptions::validate() const {
  check_fields(*this, "GasOptions");
  material.validate();
}

Packing make_granular_gas(const GasOptions& o) {
  o.validate();
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  Packing p;
  p.material = o.material;
  p.resize(o.n);
  double solid = 0.0;
  for (int k = 0; k < o.n; ++k) {
    p.radius[k] = 0.5 * o.diameter * (1.0 + o.polydispersity * (2.0 * uni(rng) - 1.0));
    solid += (4.0 / 3.0) * M_PI * std::pow(p.radius[k], 3);
  }
  const double L = std::cbrt(solid / o.solid_fraction);
  p.cell.length = Vec3::Constant(L);
  if (L <= 4.0 * 0.5 * o.diameter * (1.0 + o.polydispersity))
    throw InputError("n = " + std::to_string(o.n) +
                     " is too small for a periodic cell (need L > 2 diameters)");
  BinGrid grid(L, o.diameter * (1.0 + o.polydispersity));
  if (o.solid_fraction < kRsaSolidFraction) {
    random_sequential_addition(p, grid, 1.0, rng, o.solid_fraction, o.solid_fraction);
  } else {  // RSA at kMonteCarloStart, then grown by Monte Carlo to the target
    const double s0 = std::cbrt(kMonteCarloStart / o.solid_fraction);
    random_sequential_addition(p, grid, s0, rng, kMonteCarloStart, o.solid_fraction);
    grow_by_monte_carlo(p, grid, s0, rng, o.solid_fraction);
  }
  return p;
}

}  // namespace granpack
