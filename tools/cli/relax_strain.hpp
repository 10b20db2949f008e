#pragma once
// relax --strain exx,eyy,ezz (relax/strained_relax.hpp): the options and the run.
#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <vector>

#include "moduli/fixed_strain.hpp"
#include "relax/relaxer.hpp"

namespace granpack::cli {

struct StrainArgs {
  std::vector<double> strain;  // --strain (empty: the stress-controlled cell)
  FixedStrainOptions options;  // its field list: --strain-stick
  Eigen::Matrix<double, 6, 1> stress = Eigen::Matrix<double, 6, 1>::Zero();  // result, Pa
  bool given() const { return !strain.empty(); }
};

void add_strain_options(CLI::App* sub, StrainArgs& a);
// relax_strained with the --strain values; keeps the final stress in a.stress.
RelaxSummary relax_at_strain(Packing& packing, const RelaxOptions& o, StrainArgs& a);
// "strain" and "stress" (Voigt, Pa) keys, or a line of text.
void add_strain_json(const StrainArgs& a, nlohmann::json& j);
void print_strain_text(const StrainArgs& a);

}  // namespace granpack::cli
