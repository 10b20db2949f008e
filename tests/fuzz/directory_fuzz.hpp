#pragma once
// A scratch run directory per fuzzing process, for the harnesses of readers that take a
// directory (the cycle's summary.json, an ensemble's sample folders).
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace granpack::fuzz {

inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() /
                   ("granpack-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d / "sample-0");
    return d;
  }();
  return dir;
}

inline void write_bytes(const std::filesystem::path& path, const std::uint8_t* data,
                        std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

}  // namespace granpack::fuzz
