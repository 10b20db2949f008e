#include "io/state_io.hpp"
#include "io/vtu_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/lammps_data.hpp"
#include "io/lammps_dump.hpp"
#include "io/native_state.hpp"
#include "io/text_fields.hpp"
#include "io/xyz_state.hpp"
#include "model/errors.hpp"

namespace granpack {
namespace {

std::string errno_text(int err) { return std::strerror(err); }

// Writes all of `text` to a new file at `tmp` and syncs it; returns 0 or the errno of the
// first failure (the file may then exist and must be removed by the caller).
int write_synced(const std::string& tmp, const std::string& text, bool* created) {
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) return errno;
  *created = true;
  const char* data = text.data();
  std::size_t left = text.size();
  int err = 0;
  while (left > 0) {
    const ssize_t done = ::write(fd, data, left);
    if (done < 0) {
      if (errno == EINTR) continue;
      err = errno;
      break;
    }
    data += done;
    left -= static_cast<std::size_t>(done);
  }
  if (err == 0 && ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && err == 0) err = errno;
  return err;
}

}  // namespace

StateFormat state_format_for_path(const std::string& path) {
  const std::string ext = detail::to_lower(std::filesystem::path(path).extension().string());
  if (ext == ".xyz" || ext == ".extxyz") return StateFormat::kExtendedXyz;
  if (ext == ".data" || ext == ".lmpdata") return StateFormat::kLammpsData;
  if (ext == ".dump" || ext == ".lammpstrj" || ext == ".lammpsdump") return StateFormat::kLammpsDump;
  return StateFormat::kNative;
}

Packing read_state(const std::string& path) {
  if (is_vtu_path(path))
    throw InputError(path + ": .vtu is an output format only (ParaView); read a .gps, .xyz, "
                     ".data or .dump state");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError("cannot open " + path + ": is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open " + path + ": " + errno_text(errno));
  switch (state_format_for_path(path)) {
    case StateFormat::kExtendedXyz: return read_xyz_state(in, path);
    case StateFormat::kLammpsData: return read_lammps_data(in, path);
    case StateFormat::kLammpsDump: return read_lammps_dump(in, path);
    case StateFormat::kNative: break;
  }
  return read_native_state(in, path);
}

void write_state(const Packing& packing, const std::string& path) {
  if (is_vtu_path(path)) return write_vtu(packing, path);  // and STEM-contacts.vtu
  std::ostringstream text;
  try {
    switch (state_format_for_path(path)) {
      case StateFormat::kExtendedXyz: write_xyz_state(packing, text); break;
      case StateFormat::kLammpsData: write_lammps_data(packing, text); break;
      case StateFormat::kLammpsDump: write_lammps_dump(packing, text); break;
      case StateFormat::kNative: write_native_state(packing, text); break;
    }
  } catch (const std::invalid_argument& e) {
    throw InputError("cannot write " + path + ": " + e.what());
  }
  if (!text) throw InputError("cannot write " + path + ": formatting failed");

  write_text_atomic(path, text.str());
}

void write_text_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  bool created = false;
  int err = write_synced(tmp, text, &created);
  if (err != 0) {
    if (created) std::remove(tmp.c_str());
    throw InputError("cannot write " + path + ": " + errno_text(err) +
                     (created ? " (while writing " : " (cannot create ") + tmp + ")");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    err = errno;
    std::remove(tmp.c_str());
    throw InputError("cannot write " + path + ": rename from " + tmp +
                     " failed: " + errno_text(err));
  }
}

}  // namespace granpack
