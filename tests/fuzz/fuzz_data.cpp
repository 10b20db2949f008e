// libFuzzer harness of the .data reader (io/lammps_data.hpp): see state_reader_fuzz.hpp.
#include "io/lammps_data.hpp"
#include "state_reader_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return granpack::fuzz::read_write_read(data, size, "fuzz.data", granpack::read_lammps_data,
                                         granpack::write_lammps_data);
}
