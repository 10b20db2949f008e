#include "protocol/granular_gas.hpp"

#include <cmath>
#include <random>

#include "contact/neighbor_list.hpp"
#include "model/errors.hpp"

namespace granpack {

void GasOptions::validate() const {
  require_range("n", n, 2.0, 1e9, true);
  require_range("diameter", diameter, 0.0, INFINITY, false);
  require_range("polydispersity", polydispersity, 0.0, 0.9, true);
  require_range("solid_fraction", solid_fraction, 0.0, 0.38, false);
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
  // Grid of bins one largest diameter wide for the overlap test.
  const double dmax = o.diameter * (1.0 + o.polydispersity);
  const int nb = L / dmax >= 3.0 ? static_cast<int>(L / dmax) : 1;  // 27-bin stencil needs 3
  std::vector<std::vector<int>> bins(static_cast<std::size_t>(nb) * nb * nb);
  auto bin = [&](double x) { return std::min(nb - 1, static_cast<int>(x / L * nb)); };
  const long max_tries = 1000L * o.n + 100000L;
  long tries = 0;
  for (int k = 0; k < o.n; ++k) {
    for (;;) {
      if (++tries > max_tries)
        throw InputError("granular gas: could not place grain " + std::to_string(k) +
                         " without overlap at solid fraction " +
                         std::to_string(o.solid_fraction) + "; lower it");
      const Vec3 x(uni(rng) * L, uni(rng) * L, uni(rng) * L);
      const int bx = bin(x[0]), by = bin(x[1]), bz = bin(x[2]);
      bool free = true;
      const int reach = nb >= 3 ? 1 : 0;
      for (int dx = -reach; dx <= reach && free; ++dx)
        for (int dy = -reach; dy <= reach && free; ++dy)
          for (int dz = -reach; dz <= reach && free; ++dz) {
            const int ox = (bx + dx + nb) % nb, oy = (by + dy + nb) % nb, oz = (bz + dz + nb) % nb;
            for (int q : bins[(static_cast<std::size_t>(ox) * nb + oy) * nb + oz]) {
              const double rs = p.radius[k] + p.radius[q];
              if (p.cell.minimum_image(p.position[q] - x).squaredNorm() < rs * rs) {
                free = false;
                break;
              }
            }
          }
      if (!free) continue;
      p.position[k] = x;
      bins[(static_cast<std::size_t>(bx) * nb + by) * nb + bz].push_back(k);
      break;
    }
  }
  return p;
}

}  // namespace granpack
