#include "relax_strain.hpp"

#include <cstdio>

#include "field_options.hpp"
#include "protocol/result_json.hpp"
#include "relax/strained_relax.hpp"

namespace granpack::cli {

void add_strain_options(CLI::App* sub, StrainArgs& a) {
  sub->add_option("--strain", a.strain,
                  "exx,eyy,ezz: strain the cell (L_a -> (1 + e_a) L_a) and hold it fixed while "
                  "the grains relax, with any --solver (dem drives the cell there within --imax; "
                  "the stress criterion is left out; -p sets the units of the criteria): the "
                  "finite-difference check of `moduli`, and a pure shear e,-e,0 at a fixed cell")
      ->delimiter(',')->expected(3)->check(CLI::Range(-0.0999999, 0.0999999));
  add_fields(sub, a.options);  // --strain-stick
}

RelaxSummary relax_at_strain(Packing& packing, const RelaxOptions& o, StrainArgs& a) {
  FixedStrainOptions f = a.options;
  f.strain = Vec3(a.strain[0], a.strain[1], a.strain[2]);
  const StrainedRelaxResult r = relax_strained(packing, o, f);
  a.stress = r.stress;
  return r.summary;
}

void add_strain_json(const StrainArgs& a, nlohmann::json& j) {
  add_strained_cell_json(Vec3(a.strain[0], a.strain[1], a.strain[2]), a.stress, j);
}

void print_strain_text(const StrainArgs& a) {
  std::printf("strained cell: e = (%.6g, %.6g, %.6g); Cauchy stress, Pa (xx yy zz yz xz xy):",
              a.strain[0], a.strain[1], a.strain[2]);
  for (int m = 0; m < 6; ++m) std::printf(" %.10g", a.stress[m]);
  std::printf("\n");
}

}  // namespace granpack::cli
