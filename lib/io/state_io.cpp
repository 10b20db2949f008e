#include "io/state_io.hpp"
#include "io/vtu_writer.hpp"

#include <fcntl.h>
#include <sys/stat.h>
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

// Writes all of `text` to `fd`; 0 or the errno of the failure.
int write_all(int fd, const std::string& text) {
  const char* data = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t done = ::write(fd, data, left);
    if (done < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    data += done;
    left -= static_cast<std::size_t>(done);
  }
  return 0;
}

// Writes all of `text` to a new file at `tmp` and syncs it; returns 0 or the errno of the
// first failure (the file may then exist and must be removed by the caller).
int write_synced(const std::string& tmp, const std::string& text, bool* created) {
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) return errno;
  *created = true;
  int err = write_all(fd, text);
  if (err == 0 && ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && err == 0) err = errno;
  return err;
}

// The streams written in place (never renamed over: they are not files).
bool is_standard_stream(const std::string& path) {
  return path == "/dev/null" || path == "/dev/stdout" || path == "/dev/stderr";
}

// Writes `text` to a standard stream: the process's own stdout or stderr, or /dev/null
// opened without creating; 0 or the errno.
int write_in_place(const std::string& path, const std::string& text) {
  if (path == "/dev/stdout") return write_all(STDOUT_FILENO, text);
  if (path == "/dev/stderr") return write_all(STDERR_FILENO, text);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) return errno;
  const int err = write_all(fd, text);
  if (::close(fd) != 0 && err == 0) return errno;
  return err;
}

std::string node_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  return "a special file";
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
    packing.validate();  // a state granpack could not read back is never written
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
  if (is_standard_stream(path)) {
    const int err = write_in_place(path, text);
    if (err != 0) throw InputError("cannot write " + path + ": " + errno_text(err));
    return;
  }
  // A FIFO, a socket, a device or a directory at PATH would be replaced by the rename.
  struct stat st;
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    throw InputError("cannot write " + path + ": " + node_kind(st.st_mode) +
                     ", not a regular file (granpack writes files by replacing them whole; "
                     "only /dev/null, /dev/stdout and /dev/stderr are written in place)");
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
