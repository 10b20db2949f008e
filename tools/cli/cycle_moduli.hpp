#pragma once
// cycle --moduli: the elastic moduli of every finished level of a cycle directory.
#include <string>

#include "moduli/moduli_options.hpp"

namespace granpack::cli {

// Writes DIR/moduli.csv, one row per finished level (DIR/states/level-NNN.gps, NNN <
// levels): level, pressure (Pa), bulk_modulus, shear_modulus, bulk_modulus_voigt,
// shear_modulus_voigt (Pa; empty when not rigid), rigid (0/1). The rows join cycle.csv
// on `level`.
void write_cycle_moduli(const std::string& dir, int levels, const ModuliOptions& options);

}  // namespace granpack::cli
