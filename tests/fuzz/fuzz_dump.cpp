// libFuzzer harness of the .dump reader (io/lammps_dump.hpp): see state_reader_fuzz.hpp.
#include "io/lammps_dump.hpp"
#include "state_reader_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return granpack::fuzz::read_write_read(data, size, "fuzz.dump", granpack::read_lammps_dump,
                                         granpack::write_lammps_dump);
}
