#pragma once
// cycle --moduli (and granpack.cycle(moduli=True)): the elastic moduli of every finished
// level of a cycle directory (moduli/elastic_moduli.hpp).
#include <string>

#include "moduli/moduli_options.hpp"

namespace granpack {

// Writes DIR/moduli.csv, one row per finished level (DIR/states/level-NNN.gps, NNN <
// levels): level, pressure (Pa), bulk_modulus, shear_modulus, bulk_modulus_voigt,
// shear_modulus_voigt (Pa; empty when not rigid), rigid (0/1). The rows join cycle.csv
// on `level`. Throws InputError when DIR/moduli.csv cannot be written.
void write_cycle_moduli(const std::string& dir, int levels, const ModuliOptions& options);

}  // namespace granpack
