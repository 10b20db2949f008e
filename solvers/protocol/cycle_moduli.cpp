#include "protocol/cycle_moduli.hpp"

#include <cstdio>
#include <fstream>

#include "io/state_io.hpp"
#include "model/errors.hpp"
#include "moduli/elastic_moduli.hpp"

namespace granpack {

void write_cycle_moduli(const std::string& dir, int levels, const ModuliOptions& options) {
  const std::string path = dir + "/moduli.csv";
  std::ofstream out(path);
  if (!out) throw InputError("cannot write " + path);
  out << "level,pressure,bulk_modulus,shear_modulus,bulk_modulus_voigt,shear_modulus_voigt,rigid\n";
  char buf[256];
  for (int k = 0; k < levels; ++k) {
    std::snprintf(buf, sizeof buf, "%s/states/level-%03d.gps", dir.c_str(), k);
    const Packing p = read_state(buf);
    const ElasticModuli m = elastic_moduli(p, options);
    auto field = [&](double x) { return m.rigid ? format_number(x, 10) : std::string(); };
    out << k << ',' << format_number(p.pressure, 10) << ',' << field(m.bulk) << ',' << field(m.shear)
        << ',' << format_number(m.bulk_voigt, 10) << ',' << format_number(m.shear_voigt, 10) << ','
        << (m.rigid ? 1 : 0) << '\n';
  }
}

}  // namespace granpack
