#pragma once
// Initial disordered states: a "granular gas" of non-overlapping grains at rest in a cubic
// periodic cell. Below Phi = 0.38 they are placed by random sequential addition (RSA jams
// near 0.38 in 3D). A denser gas, up to 0.55, is placed by RSA
// at 0.30 with radii scaled down, then grown to full size by hard-sphere Monte Carlo (random
// moves that overlap nothing, radii inflated after each sweep): a dense random fluid, as an
// assembling process would start from (the hard-sphere fluid freezes at 0.494, but the
// growth is too fast for crystals to form; analyze --bond-order checks it).
#include <cstdint>

#include "model/option_fields.hpp"
#include "model/packing.hpp"

namespace granpack {

constexpr double kRsaSolidFraction = 0.38;  // RSA below, Monte Carlo growth above
constexpr double kMonteCarloStart = 0.30;   // RSA fraction the growth starts from
constexpr double kMaxGasSolidFraction = 0.55;

struct GasOptions {
  int n = 1000;
  double diameter = 1e-3;        // m
  double polydispersity = 0.0;   // radii uniform in R (1 +- this), 0: equal spheres
  // (0, 0.55]; >= 0.38: RSA + Monte Carlo growth. 0.45 for every protocol: from it D is
  // the paper's D (Table I: Phi 0.5924 +- 0.0009 against 0.5923 +- 0.0006, n = 4000, five
  // samples), and A and B are where a gas at 0.35 puts them (docs/validation.md). Before
  // 0.45 the default was 0.35; a preparation or ensemble record made with another value
  // keeps it on resume when --phi0 is not given (tools/cli/preparation_record.hpp).
  double solid_fraction = 0.45;
  std::uint64_t seed = 1;
  Material material;

  // The gas's fields (model/option_fields.hpp); the material is the commands' own.
  template <class Self, class Visit>
  static void for_each_field(Self& o, Visit&& visit) {
    visit(FieldInfo("n", "Number of grains").in(closed_open_range(2.0, 1e9)), o.n);
    visit(FieldInfo("seed", "Random seed of the gas"), o.seed);
    visit(FieldInfo("phi0", "Solid fraction of the initial gas, at rest: random sequential "
                            "addition below 0.38; from 0.38 to 0.55 RSA at 0.30 grown by "
                            "hard-sphere Monte Carlo (a dense random fluid)")
              .in(open_closed_range(0.0, kMaxGasSolidFraction)),
          o.solid_fraction);
    visit(FieldInfo("diameter", "Grain diameter a, m").in(above(0.0)), o.diameter);
    visit(FieldInfo("polydispersity", "Radii uniform in R(1 +- this); 0 = equal spheres as in "
                                      "the paper")
              .in(closed_open_range(0.0, 0.9)),
          o.polydispersity);
  }
  void validate() const;
};

// Throws InputError if a grain cannot be placed (solid fraction too high) or the growth
// stalls.
Packing make_granular_gas(const GasOptions& options);

}  // namespace granpack
