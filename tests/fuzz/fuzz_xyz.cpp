// libFuzzer harness of the .xyz reader (io/xyz_state.hpp): see state_reader_fuzz.hpp.
#include "io/xyz_state.hpp"
#include "state_reader_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return granpack::fuzz::read_write_read(data, size, "fuzz.xyz", granpack::read_xyz_state,
                                         granpack::write_xyz_state);
}
