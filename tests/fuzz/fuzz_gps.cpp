// libFuzzer harness of the .gps reader (io/native_state.hpp): see state_reader_fuzz.hpp.
#include "io/native_state.hpp"
#include "state_reader_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return granpack::fuzz::read_write_read(data, size, "fuzz.gps", granpack::read_native_state,
                                         granpack::write_native_state);
}
