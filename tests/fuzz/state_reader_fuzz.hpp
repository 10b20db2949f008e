#pragma once
// What every state-reader harness checks (libFuzzer, tests/fuzz/README.md): any input is
// read or refused with an InputError, never a crash, a hang or another exception; a state
// that is read writes out and reads back (its writer's format) without error.
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <sstream>
#include <string>

#include "model/errors.hpp"
#include "model/packing.hpp"

namespace granpack::fuzz {

template <class Read, class Write>
int read_write_read(const std::uint8_t* data, std::size_t size, const char* name, Read read,
                    Write write) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  Packing p;
  try {
    p = read(in, name);
  } catch (const InputError&) {
    return 0;  // refused: the expected answer to most inputs
  }
  std::ostringstream out;
  write(p, out);
  std::istringstream again(out.str());
  try {
    read(again, name);
  } catch (const InputError& e) {
    std::fprintf(stderr, "a state read from the input does not read back: %s\n", e.what());
    std::abort();
  }
  return 0;
}

}  // namespace granpack::fuzz
